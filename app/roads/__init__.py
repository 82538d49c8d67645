"""Road distances and travel times from OpenStreetMap: Valhalla in process on routing tiles built from an
extract (`tiles.py`, `embedded.py`), behind one engine interface (`engine.py`) that `resolve.py` turns a
spec's `"metric": "road"` into numbers with, falling back to great-circle distances, said in the notes."""
