"""Attached files: a CSV of locations becomes a ProblemSpec; instance texts are recognised by their content."""

from __future__ import annotations

import pytest

from app.api.uploads import UploadError, read_csv, read_upload

TSP = "NAME : t3\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n1 0 0\n2 3 4\n3 6 0\nEOF\n"


def test_a_planar_csv_starts_at_its_first_row() -> None:
    spec = read_csv("label,x,y,demand\nDepot,0,0,\nA,3,4,2\nB,6,0,1\n")
    assert [loc.label for loc in spec.locations] == ["Depot", "A", "B"]
    assert spec.routes.start == "Depot" and spec.metric.value == "euclidean"
    assert [loc.demand for loc in spec.locations] == [0.0, 2.0, 1.0]


def test_a_geographic_csv_with_semicolons_windows_and_a_marked_depot() -> None:
    """lat/lon columns mean haversine; a `depot` column picks the start; windows are read as pairs."""
    text = "name;latitude;longitude;ready;due;depot\nShop;41.9;-87.6;8;12;\nHub;42.0;-87.7;;;yes\n"
    spec = read_csv(text)
    assert spec.metric.value == "haversine_km" and spec.routes.start == "Hub"
    assert spec.locations[0].window == (8.0, 12.0) and spec.locations[1].window is None


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ("label,x,y\n", "at least one location"),
        ("label,east,north\nA,1,2\n", "must name x and y"),
        ("label,x,y\nA,1,2\nB,one,2\n", "line 3: x 'one' is not a number"),
    ],
)
def test_an_unreadable_csv_says_why(text: str, message: str) -> None:
    with pytest.raises(UploadError, match=message):
        read_csv(text, "f.csv")


def test_instance_texts_are_recognised_whatever_the_file_is_called() -> None:
    assert read_upload("berlin.tsp", TSP) == {"kind": "instance", "format": "tsplib"}
    assert read_upload("mystery.txt", TSP) == {"kind": "instance", "format": "tsplib"}
    reading = read_upload("stops.csv", "label,x,y\nD,0,0\nA,1,1\n")
    assert reading["kind"] == "problem" and reading["problem"]["routes"]["start"] == "D"
    with pytest.raises(UploadError, match="broken.tsp"):
        read_upload("broken.tsp", "NAME : x\nDIMENSION : two\n")
