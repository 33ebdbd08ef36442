"""Error messages quote values and files only as short, safe excerpts; huge numbers are one line (issue 20)."""

from __future__ import annotations

import re

import pytest

from railfw import params
from railfw.errors import EXCERPT_CHARS, EXPECTED_CHARS, ConfigError, excerpt, shortened


def _longest_run(text: str, char: str) -> int:
    return max((len(m) for m in re.findall(f"{re.escape(char)}+", text)), default=0)


def test_a_huge_value_is_quoted_as_a_short_excerpt():
    message = str(ConfigError("study.name", "x" * 149_000, "must be one of receptance"))
    assert len(message) < 150 and "…" in message and message.endswith(": must be one of receptance")
    assert _longest_run(message, "x") < EXCERPT_CHARS


def test_short_values_are_quoted_as_before():
    assert str(ConfigError("seed", 1.5, "x")) == "seed=1.5: x"
    assert str(ConfigError("rail.model", "timoshenk", "y")) == "rail.model='timoshenk': y"
    assert str(ConfigError("track", None, "missing")) == "track=null: missing"
    assert str(ConfigError("k", {"a": [1, 2]}, "z")) == "k={'a': [1, 2]}: z"


def test_a_long_path_keeps_its_file_name():
    path = "/data/" + "deep/" * 40 + "layout_site_a.csv"
    shown = excerpt(path)
    assert len(shown) <= EXCERPT_CHARS and shown.startswith("'/data/deep/") and shown.endswith("layout_site_a.csv'")


def test_control_characters_are_escaped_in_value_and_expected():
    message = str(ConfigError("track.layout_file", "a\x1b[2J\nb", "header 'x\x1b]0;pwned\x07\r\n\u202e' unknown"))
    assert message.isprintable() and "\n" not in message
    assert "\\x1b[2J\\n" in message and "\\x07\\r\\n\\u202e" in message


def test_huge_containers_and_numbers_are_not_written_out():
    for value in ([0.1] * 1_000_000, {f"k{i}": i for i in range(100_000)}, 10 ** 4000):
        assert len(str(ConfigError("k", value, "e"))) <= EXCERPT_CHARS + 5


def test_a_long_expected_text_is_cut_in_the_middle_and_keeps_its_advice():
    message = str(ConfigError("k", 1, "header " + "h" * 100_000 + " not understood; give a CSV file"))
    assert len(message) <= EXPECTED_CHARS + 20 and message.endswith("not understood; give a CSV file")


def test_shortened_has_no_quotes():
    assert shortened("position,stiffness") == "position,stiffness"
    assert len(shortened("a" * 1000)) == EXCERPT_CHARS


@pytest.mark.parametrize("reader", ["positive", "non_negative", "integer", "fraction"])
def test_an_integer_of_400_digits_is_a_config_error(reader):
    with pytest.raises(ConfigError, match=r"^seed=\d+…\d+: must be a finite number \(this integer is beyond the float"):
        getattr(params, reader)({"seed": int("9" * 400)}, "seed")


def test_a_csv_header_is_quoted_as_a_short_excerpt(tmp_path):
    from railfw.parameter_tables import read_csv

    file = tmp_path / "rough.csv"
    file.write_text("secret" * 5000 + "\x1b[2J,level\n0.01,1\n0.02,2\n")
    with pytest.raises(ConfigError, match="header") as info:
        read_csv(str(file), "study.roughness.wheel.file", {"wavelength_m": 1.0}, ["level_db"])
    message = str(info.value)
    assert message.count("secret") * len("secret") < EXCERPT_CHARS and message.isprintable()
    assert message.endswith("and rows of two numbers")  # the advice is kept


def test_a_layout_header_is_quoted_as_a_short_excerpt(tmp_path):
    from railfw.assembly.layout import read_layout_file

    file = tmp_path / "passwd"
    file.write_text("root:x:0:0:root:/root:/bin/bash" + ":secret" * 3000 + "\x1b[2J\n" + "x:1\n" * 3)
    with pytest.raises(ConfigError, match="missing column position") as info:
        read_layout_file(file)
    assert info.value.key == "track.layout_file"
    assert str(info.value).count("secret") * len(":secret") < EXCERPT_CHARS and str(info.value).isprintable()
    file.write_text("position,other" + "y" * 10_000 + "\n0,1\n1,2\n")
    with pytest.raises(ConfigError, match="unknown column othery") as info:
        read_layout_file(file)
    assert _longest_run(str(info.value), "y") < EXCERPT_CHARS
    file.write_text("position\n0\n" + "z" * 10_000 + "\n")
    with pytest.raises(ConfigError, match="not a number in") as info:
        read_layout_file(file)
    assert _longest_run(str(info.value), "z") < EXCERPT_CHARS


def test_every_railfw_error_is_one_short_line():
    from railfw.errors import MESSAGE_CHARS, PluginError

    message = str(PluginError(f"study.name={'x' * 100_000!r}: no plugin of that name\nregistered: a, b"))
    assert len(message) <= MESSAGE_CHARS and message.isprintable() and message.endswith("registered: a, b")
