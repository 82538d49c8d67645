"""Find the JSON object in a model's reply: servers without structured output wrap it in prose or fences."""

from __future__ import annotations

import json
from typing import Any


def first_json_object(text: str) -> dict[str, Any]:
    """The first decodable JSON object in `text`; ValueError in words when there is none."""
    decoder = json.JSONDecoder()
    start = text.find("{")
    while start != -1:
        try:
            value, _ = decoder.raw_decode(text, start)
        except json.JSONDecodeError:
            start = text.find("{", start + 1)
            continue
        if isinstance(value, dict):
            return value
        start = text.find("{", start + 1)
    raise ValueError("the reply holds no JSON object")
