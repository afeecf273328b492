"""The JSON Schema (draft 2020-12) of a ``pinsym.system/1`` table, shipped as ``tables/schema.json``.

It states the form a consumer can validate with any JSON Schema library (every field, its type and
the text of its exact numbers); what it cannot state (ids in the strings' order, children of the
slots' prototiles, f M = area_factor f, strings read off collars) is the checkers' work
(:func:`pinsym.tables.systems.load_table`, ``proofs/check_table.py``). ``pinsym enumerate`` writes it
beside the tables and the tests validate every shipped table against it with ``jsonschema``.
"""

from __future__ import annotations

import json

__all__ = ["SCHEMA", "SCHEMA_FILE", "schema_json"]

SCHEMA_FILE = "schema.json"

_RATIONAL = r"-?[0-9]+(/[0-9]+)?"
_SURD = rf"^({_RATIONAL}|({_RATIONAL})?([+-]|^-?)([0-9]+(/[0-9]+)?\*)?sqrt[0-9]+)$"  # a, b*sqrtd, a+b*sqrtd
_TERM = r"([0-9]+(/[0-9]+)?(\*z(\^[0-9]+)?)?|z(\^[0-9]+)?)"
_CYCLOTOMIC = rf"^-?{_TERM}([+-]{_TERM})*$"  # a polynomial in z with rational coefficients
_NAME = r"^[a-z0-9]([a-z0-9._-]{0,62}[a-z0-9])?$"


def _object(properties: dict, optional: tuple = ()) -> dict:
    return {"type": "object", "required": sorted(k for k in properties if k not in optional),
            "additionalProperties": False, "properties": properties}


def _array(items: dict, **limits) -> dict:
    return {"type": "array", "items": items, **limits}


_ID = {"type": "integer", "minimum": 0}
_SURD_TEXT = {"type": "string", "pattern": _SURD}
_Z_TEXT = {"type": "string", "pattern": _CYCLOTOMIC}
_MAP = {"linear": _Z_TEXT, "offset": _Z_TEXT, "reflect": {"type": "boolean"}}

SCHEMA = {
    "$schema": "https://json-schema.org/draft/2020-12/schema",
    "$id": "https://pinsym.invalid/schema/pinsym.system/1",
    "title": "pinsym.system/1: one substitution tiling's configuration table (tables/README.md)",
    **_object({
        "schema": {"const": "pinsym.system/1"},
        "conventions": {"type": "object", "additionalProperties": {"type": "string"}},
        "system": _object({
            "name": {"type": "string", "pattern": _NAME},
            "field": {"type": "integer", "minimum": 3},
            "prototiles": _array(_object({
                "name": {"type": "string", "minLength": 1},
                "points": _array({"type": "array", "prefixItems": [{"type": "string", "minLength": 1}, _Z_TEXT],
                                  "items": False, "minItems": 2}, minItems=3),
                "glue": _array({"type": "string"}, minItems=2, maxItems=2),
            }, optional=("glue",)), minItems=1),
            "substitution": {"type": "object", "additionalProperties": _array(
                _object({"tile": {"type": "string"}, **_MAP}), minItems=1)},
        }),
        "area_factor": _SURD_TEXT,
        "orientations": {"type": "object", "additionalProperties": {"type": ["integer", "null"], "minimum": 1}},
        "vertex_stars": _object({
            "decorated": _array({"type": "string", "minLength": 1}),
            "frequencies": _array(_SURD_TEXT),
            "count": _ID, "count_up_to_mirror": _ID, "count_by_shape": _ID,
        }),
        "count": {"type": "integer", "minimum": 1},
        "configurations": _array(_object({
            "id": _ID,
            "string": {"type": "string", "minLength": 1},
            "prototile": {"type": "string"},
            "reflected": {"type": "boolean"},
            "children": _array(_ID, minItems=1),
            "frequency": _SURD_TEXT,
            "offset": _Z_TEXT,
            "collar": _array(_object({"prototile": {"type": "string"}, **_MAP}), minItems=1),
            "child_maps": _array(_object(_MAP), minItems=1),
        }, optional=("child_maps",)), minItems=1),
    }),
}


def schema_json() -> str:
    """The canonical text of ``tables/schema.json``: ``indent=1`` JSON, a final newline."""
    return json.dumps(SCHEMA, indent=1) + "\n"
