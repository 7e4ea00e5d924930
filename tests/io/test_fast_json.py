"""Documents are parsed by orjson where it reads them as the standard library does, and
by the standard library (which names the problem) everywhere else."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from floored.errors import InputError
from floored.io import native
from floored.io.native import dumps_document, fast_json, loads_document

LAB = Path(__file__).resolve().parents[2] / "resources" / "lab.floored.json"
HEAD = '{"format":"floored","version":1,"units":"m","landmarks":[],"traces":[]'


def test_orjson_reads_a_document_as_the_standard_library_does() -> None:
    raw = LAB.read_bytes()
    assert fast_json(raw) == json.loads(raw)
    assert dumps_document(loads_document(raw)) == dumps_document(
        native.parse_document(json.loads(raw))
    )


def test_an_integer_beyond_64_bits_is_kept_exactly() -> None:
    big = 123456789012345678901234567890
    raw = (HEAD + f',"survey":{{"count":{big}}}}}').encode()
    assert fast_json(raw) is None  # orjson would read it as a float
    assert loads_document(raw).extra["survey"]["count"] == big


@pytest.mark.parametrize(
    ("text", "message"),
    [
        (HEAD + ',"name":"\\ud800"}', "name"),  # a lone surrogate: the JSON path
        (HEAD + ',"georef":{"origin_lon":NaN,"origin_lat":0,"rotation_deg":0}}', "origin_lon"),
        (HEAD + ",", "malformed JSON"),
    ],
)
def test_what_orjson_refuses_the_standard_library_explains(text: str, message: str) -> None:
    assert fast_json(text.encode()) is None
    with pytest.raises(InputError, match=message):
        loads_document(text.encode())


@pytest.mark.parametrize(
    "number",
    ["-9223372036854775809", "18446744073709551616", "1234567890123456789012345", "-" + "9" * 30],
)
def test_integers_that_orjson_would_read_as_floats_go_to_the_standard_library(number) -> None:
    for raw in (number, f"[{number}]", f'{{"a":{number}}}', f"[1.5, {number} ]"):
        assert fast_json(raw.encode()) is None, raw
    assert loads_document((HEAD + f',"n":{number}}}').encode()).extra["n"] == int(number)


@pytest.mark.parametrize(
    "number",
    [
        "0.00018929857627027414",
        "1.2345678901234567e-300",
        "12345678901234567890.5",
        "-1" + "0" * 17,
    ],
)
def test_long_fractions_and_64_bit_integers_stay_with_orjson(number) -> None:
    raw = f'[{number},{{"x":{number}}}]'.encode()
    assert fast_json(raw) == json.loads(raw)
