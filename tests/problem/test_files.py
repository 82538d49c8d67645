"""parse_instance_file: the extension decides, else the content; file errors stay OSError."""

from __future__ import annotations

from pathlib import Path

import pytest

from app.problem.instances import InstanceError, guess_format, parse_instance_file
from app.problem.spec import Metric
from tests.problem.helpers import DATA, data


@pytest.mark.parametrize(
    ("name", "metric"),
    [("eil51.tsp", Metric.euc_2d), ("A-n32-k5.vrp", Metric.euc_2d), ("C101.txt", Metric.euclidean_trunc1)],
)
def test_extension_picks_the_reader(name: str, metric: Metric) -> None:
    assert parse_instance_file(DATA / name).metric is metric
    assert parse_instance_file(str(DATA / name)).metric is metric


@pytest.mark.parametrize(
    ("name", "fmt"),
    [
        ("eil51.tsp", "tsplib"),
        ("gr17.tsp", "tsplib"),
        ("A-n32-k5.vrp", "vrplib"),
        ("C101.txt", "solomon"),
        ("tiny.txt", "solomon"),
        ("tiny_multi_depot.vrp", "vrplib"),
    ],
)
def test_content_alone_tells_the_format(name: str, fmt: str) -> None:
    assert guess_format(data(name)) == fmt


def test_unknown_extension_and_txt_holding_tsplib_are_sniffed(tmp_path: Path) -> None:
    (tmp_path / "cities.dat").write_text(data("berlin52.tsp"))
    (tmp_path / "cvrp.txt").write_text(data("A-n32-k5.vrp"))
    assert parse_instance_file(tmp_path / "cities.dat").name == "berlin52"
    assert parse_instance_file(tmp_path / "cvrp.txt").routes.max_count == 7


def test_explicit_format_wins_over_the_extension(tmp_path: Path) -> None:
    (tmp_path / "x.tsp").write_text(data("tiny.txt"))
    assert parse_instance_file(tmp_path / "x.tsp", "solomon").name == "TINY4"
    with pytest.raises(InstanceError, match="line 1: expected a 'KEY : value' line"):
        parse_instance_file(tmp_path / "x.tsp")


def test_encodings_and_undecidable_content(tmp_path: Path) -> None:
    latin = tmp_path / "latin.tsp"
    latin.write_bytes(data("tiny.tsp").replace("hand-made", "fait main, été").encode("latin-1"))
    assert parse_instance_file(latin).name == "tiny5"
    bom = tmp_path / "bom.vrp"
    bom.write_bytes(b"\xef\xbb\xbf" + data("A-n32-k5.vrp").encode())
    assert parse_instance_file(bom).name == "A-n32-k5"
    junk = tmp_path / "junk.bin"
    junk.write_bytes(bytes(range(256)))
    with pytest.raises(InstanceError, match="cannot tell the instance format"):
        parse_instance_file(junk)


def test_a_missing_file_is_an_os_error(tmp_path: Path) -> None:
    with pytest.raises(FileNotFoundError):
        parse_instance_file(tmp_path / "absent.tsp")
