"""Unreadable texts raise InstanceError naming what is wrong, with the 1-based line where there is one."""

from __future__ import annotations

import pytest

from app.problem.instances import InstanceError, parse_instance, parse_solution, parse_tour
from tests.problem.helpers import data, read_error

TSP_HEAD = "NAME : bad\nTYPE : TSP\nDIMENSION : 3\nEDGE_WEIGHT_TYPE : EUC_2D\nNODE_COORD_SECTION\n"  # lines 1-5


def _explicit(layout: str, weights: str) -> str:
    return (
        f"NAME: m\nTYPE: TSP\nDIMENSION: 4\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: {layout}\n"
        f"EDGE_WEIGHT_SECTION\n{weights}\nEOF\n"
    )  # the section is line 6


TSPLIB_CASES = [
    ("", None, "the text is empty"),
    (" \n\t\n", None, "the text is empty"),
    ("hello world\n", 1, "expected a 'KEY : value' line or a section name, got 'hello world'"),
    ("\x00\xff\x89PNG", 1, "expected a 'KEY : value' line"),
    (TSP_HEAD + "1 0 0\n2 abc 1\n3 4 4\nEOF\n", 7, "expected 3 numbers in NODE_COORD_SECTION, got '2 abc 1'"),
    (TSP_HEAD + "1 0 0\nabc\n3 4 4\n", 7, "expected 3 numbers in NODE_COORD_SECTION, got 'abc'"),
    (TSP_HEAD + "1 0 0\n2 1 nan\n3 4 4\n", 7, "expected 3 numbers"),
    (TSP_HEAD + "1 0 0\n2 1 1\n3 4", 8, "expected 3 numbers in NODE_COORD_SECTION, got '3 4'"),  # cut mid-row
    (TSP_HEAD + "1 0 0\n2 1 1\n", 5, "lists 2 nodes, but DIMENSION is 3 (node 3 is missing)"),  # cut short
    (TSP_HEAD + "1 0 0\n2 1 1\n3 2 2\n4 3 3\nEOF\n", 9, "node 4 in NODE_COORD_SECTION is outside 1..3"),
    (TSP_HEAD + "1 0 0\n1 1 1\n3 2 2\n", 7, "node 1 appears twice in NODE_COORD_SECTION (first on line 6)"),
    (TSP_HEAD + "1 0 0\n2.5 1 1\n3 2 2\n", 7, "node number '2.5' in NODE_COORD_SECTION is not a whole number"),
    (TSP_HEAD + "1 0 0\n2 1e300 1\n3 2 2\n", 7, "coordinate 1e+300 is too large"),
    (TSP_HEAD.replace("DIMENSION : 3", "DIMENSION : three") + "1 0 0\n", 3, "DIMENSION must be a whole number"),
    (TSP_HEAD.replace("DIMENSION : 3", "DIMENSION : 0") + "1 0 0\n", 3, "DIMENSION must be a whole number"),
    (TSP_HEAD.replace("DIMENSION : 3", "DIMENSION : 200000"), 3, "more than the 100000 locations"),
    (TSP_HEAD.replace("DIMENSION : 3\n", "") + "1 0 0\n", None, "DIMENSION is missing"),
    (
        TSP_HEAD.replace("DIMENSION : 3", "DIMENSION : 3\nDIMENSION : 4"),
        4,
        "DIMENSION is given twice (first on line 3)",
    ),
    (TSP_HEAD + "1 0 0\n2 1 1\n3 2 2\nNODE_COORD_SECTION\n", 9, "NODE_COORD_SECTION appears twice"),
    (TSP_HEAD.replace("EUC_2D", "EUC_3D") + "1 0 0\n2 1 1\n3 2 2\n", 4, "EDGE_WEIGHT_TYPE EUC_3D is not supported"),
    (
        TSP_HEAD.replace("EDGE_WEIGHT_TYPE : EUC_2D\n", "") + "1 0 0\n2 1 1\n3 2 2\n",
        None,
        "EDGE_WEIGHT_TYPE is missing",
    ),
    (TSP_HEAD.replace("EUC_2D", "") + "1 0 0\n2 1 1\n3 2 2\n", 4, "EDGE_WEIGHT_TYPE has no value"),
    ("NAME: x\nDIMENSION: 3\nEDGE_WEIGHT_TYPE: CEIL_2D\nEOF\n", None, "NODE_COORD_SECTION is missing"),
    (
        TSP_HEAD.replace("TYPE : TSP", "TYPE : CVRP"),
        2,
        "TYPE CVRP is not a travelling salesman problem (TSP or ATSP); read it as vrplib",
    ),
    (
        _explicit("UPPER_ROW", "1 2 3\n4 5"),
        6,
        "EDGE_WEIGHT_SECTION has 5 numbers, but UPPER_ROW for DIMENSION 4 needs 6",
    ),
    (_explicit("FULL_MATRIX", "0 1 2 3 1 0 4 5 2 4 0 6 3 5 6 0 7"), 6, "has 17 numbers, but FULL_MATRIX"),
    (_explicit("LOWER_ROW", "1\n2 x\n4 5 6"), 8, "expected numbers in EDGE_WEIGHT_SECTION, got 'x'"),
    (_explicit("LOWER_ROW", "1\n2 3\n4 -5 6"), 9, "EDGE_WEIGHT_SECTION has a negative distance"),
    (_explicit("TRIANGLE", "1 2 3 4 5 6"), 5, "EDGE_WEIGHT_FORMAT TRIANGLE is not supported"),
    (_explicit("UPPER_ROW", "1").replace("EDGE_WEIGHT_FORMAT: UPPER_ROW\n", ""), None, "EDGE_WEIGHT_FORMAT is missing"),
    (
        "NAME: m\nDIMENSION: 2\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: UPPER_ROW\nEOF\n",
        None,
        "EDGE_WEIGHT_SECTION is missing",
    ),
    (
        TSP_HEAD.replace("TSP\n", "TSP\nNODE_COORD_TYPE : THREED_COORDS\n") + "1 0 0 0\n",
        3,
        "NODE_COORD_TYPE THREED_COORDS is not supported",
    ),
]


@pytest.mark.parametrize(("text", "line", "message"), TSPLIB_CASES)
def test_unreadable_tsplib_text(text: str, line: int | None, message: str) -> None:
    error = read_error("tsplib", text)
    assert error.line == line
    assert message in str(error)
    assert str(error).startswith(f"line {line}: " if line else message[:10])


def test_explicit_matrix_has_a_size_limit() -> None:
    """A listed matrix is held as lists of floats; coordinate types (GEO too) are computed when used."""
    weights = " ".join("1" for _ in range(2001 * 2000 // 2))
    text = (
        "NAME: big\nDIMENSION: 2001\nEDGE_WEIGHT_TYPE: EXPLICIT\nEDGE_WEIGHT_FORMAT: UPPER_ROW\n"
        f"EDGE_WEIGHT_SECTION\n{weights}\n"
    )
    error = read_error("tsplib", text)
    assert error.line == 5 and "at most 2000 nodes" in str(error)


VRP = data("A-n32-k5.vrp")  # CAPACITY on line 6, DEMAND_SECTION on line 40, DEPOT_SECTION on line 73


def _vrp_cut(before: str, after: str = "") -> str:
    return VRP[: VRP.index(before)] + after


VRPLIB_CASES = [
    (VRP.replace("CAPACITY : 100\n", ""), None, "CAPACITY is missing; a vrplib file must give the vehicle capacity"),
    (VRP.replace("CAPACITY : 100", "CAPACITY : lots"), 6, "CAPACITY must be a number greater than 0, got 'lots'"),
    (VRP.replace("CAPACITY : 100", "CAPACITY : 0"), 6, "CAPACITY must be a number greater than 0"),
    (VRP.replace("TYPE : CVRP", "TYPE : TSP"), 3, "TYPE TSP is not a vehicle routing problem; read it as tsplib"),
    (VRP.replace("DIMENSION : 32", "DIMENSION : 33"), 7, "NODE_COORD_SECTION lists 32 nodes, but DIMENSION is 33"),
    (VRP.replace("DIMENSION : 32", "DIMENSION : 31"), 39, "node 32 in NODE_COORD_SECTION is outside 1..31"),
    (_vrp_cut("DEMAND_SECTION"), None, "DEMAND_SECTION is missing"),
    (
        _vrp_cut("DEMAND_SECTION", "DEMAND_SECTION\n1 0\n2 19\n"),
        40,
        "DEMAND_SECTION lists 2 nodes, but DIMENSION is 32",
    ),
    (VRP.replace("\n3 21 \n", "\n3 twenty \n"), 43, "expected 2 numbers in DEMAND_SECTION, got '3 twenty'"),
    (VRP.replace("\n3 21 \n", "\n3 -21 \n"), 43, "node 3 has a negative value -21 in DEMAND_SECTION"),
    (_vrp_cut("DEPOT_SECTION"), None, "DEPOT_SECTION is missing"),
    (_vrp_cut("DEPOT_SECTION", "DEPOT_SECTION\n 1\n"), 74, "DEPOT_SECTION does not end with -1"),
    (_vrp_cut("DEPOT_SECTION", "DEPOT_SECTION\n 40\n -1\n"), 74, "node 40 in DEPOT_SECTION is outside 1..32"),
    (_vrp_cut("DEPOT_SECTION", "DEPOT_SECTION\n -1\n"), 74, "DEPOT_SECTION lists no nodes before -1"),
    (_vrp_cut("DEPOT_SECTION", "DEPOT_SECTION\n 1\n depot\n"), 75, "expected node numbers in DEPOT_SECTION"),
    (VRP.replace("CAPACITY : 100", "CAPACITY : 100\nVEHICLES : 0"), 7, "VEHICLES must be a whole number of at least 1"),
    (
        VRP.replace("EOF", "TIME_WINDOW_SECTION\n" + "".join(f"{i} 9 1\n" for i in range(1, 33))),
        77,
        "node 1 has a time window [9, 1] that closes before it opens",
    ),
]


@pytest.mark.parametrize(("text", "line", "message"), VRPLIB_CASES)
def test_unreadable_vrplib_text(text: str, line: int | None, message: str) -> None:
    error = read_error("vrplib", text)
    assert (error.line, message in str(error)) == (line, True), str(error)


SOLOMON = data("tiny.txt")  # NUMBER/CAPACITY values on line 5, the depot row on line 10


SOLOMON_CASES = [
    ("", None, "the text is empty"),
    ("hello world\n", 1, "the text ends before the VEHICLE block"),
    (data("tiny.tsp"), 2, "expected 'VEHICLE', got 'COMMENT : hand-made"),
    (SOLOMON[: SOLOMON.index("CUSTOMER")], 6, "the text ends before the CUSTOMER block"),
    (SOLOMON[: SOLOMON.index("    0  ")], 9, "the text ends before the numbers of the CUSTOMER block"),
    (SOLOMON.replace("  3         12", "  3"), 5, "expected 2 numbers in the VEHICLE block, got '3'"),
    (SOLOMON.replace("  3         12", "  0         12"), 5, "the vehicle NUMBER must be a whole number from 1"),
    (SOLOMON.replace("  3         12", "  2.5         12"), 5, "the vehicle NUMBER must be a whole number"),
    (SOLOMON.replace("  3         12", "  3         0"), 5, "the vehicle CAPACITY must be greater than 0"),
    (SOLOMON.replace("NUMBER     CAPACITY", "NUMBER\nCAP\nACITY"), 6, "expected 2 numbers in the VEHICLE block"),
    (
        SOLOMON.replace(
            "    1      3          4          4          0        100         5", "    1   3  4  4  0  100"
        ),
        11,
        "expected 7 numbers in the CUSTOMER block, got '1   3  4  4  0  100'",
    ),
    (SOLOMON + "   5  1  1  four  0  100  5\n", 15, "expected 7 numbers in the CUSTOMER block"),
    (SOLOMON + "EOF\n", 15, "expected 7 numbers in the CUSTOMER block, got 'EOF'"),
    (SOLOMON + "   2  1  1  1  0  100  5\n", 15, "customer 2 appears twice (first on line 12)"),
    (SOLOMON + "   -5  1  1  1  0  100  5\n", 15, "customer number '-5' is not a whole number >= 0"),
    (SOLOMON + "   5  1  1  -1  0  100  5\n", 15, "customer 5 has a negative DEMAND -1"),
    (SOLOMON + "   5  1  1  1  0  100  -5\n", 15, "customer 5 has a negative SERVICE TIME -5"),
    (SOLOMON + "   5  1  1  1  200  100  5\n", 15, "customer 5 has READY TIME 200 after DUE DATE 100"),
    (SOLOMON + "   " + "9" * 250 + "  1  1  1  0  100  5\n", 15, "label: String should have at most 200 characters"),
    (SOLOMON.replace("VEHICLE", "VEHICLES"), 3, "expected 'VEHICLE', got 'VEHICLES'"),
]


@pytest.mark.parametrize(("text", "line", "message"), SOLOMON_CASES)
def test_unreadable_solomon_text(text: str, line: int | None, message: str) -> None:
    error = read_error("solomon", text)
    assert (error.line, message in str(error)) == (line, True), str(error)


def test_unknown_format_is_an_instance_error() -> None:
    with pytest.raises(InstanceError, match="unknown format 'gpx'"):
        parse_instance("gpx", "x")  # type: ignore[arg-type]


def test_instance_error_is_a_value_error_with_its_parts() -> None:
    error = InstanceError("expected 3 numbers in NODE_COORD_SECTION, got 'abc'", 7)
    assert isinstance(error, ValueError)
    assert (error.line, error.reason) == (7, "expected 3 numbers in NODE_COORD_SECTION, got 'abc'")
    assert str(error) == "line 7: expected 3 numbers in NODE_COORD_SECTION, got 'abc'"
    assert str(InstanceError("DIMENSION is missing")) == "DIMENSION is missing"


@pytest.mark.parametrize(
    ("text", "line", "message"),
    [
        ("Route #1: 2 x\nCost 3\n", 1, "expected customer numbers, got 'x'"),
        ("Route #1: 2 40\n", 1, "customer 40 is outside 1..31"),
        ("Route #1: 0\n", 1, "customer 0 is outside 1..31"),
        ("Route #1: 2\nCost many\n", 2, "the cost 'many' is not a number"),
        ("Route #1: 2\nTime 5\n", 2, "expected 'Route #k: ...' or 'Cost ...'"),
        ("Cost 5\n", None, "the solution has no 'Route #k:' lines"),
    ],
)
def test_unreadable_solution_files(text: str, line: int | None, message: str) -> None:
    spec = parse_instance("vrplib", VRP)
    with pytest.raises(InstanceError) as caught:
        parse_solution("vrplib", text, spec)
    assert (caught.value.line, message in str(caught.value)) == (line, True), str(caught.value)


def test_unreadable_tours() -> None:
    with pytest.raises(InstanceError, match="line 3: TOUR_SECTION does not end with -1"):
        parse_tour("DIMENSION : 2\nTOUR_SECTION\n1 2\n")
    with pytest.raises(InstanceError, match="line 3: node 3 in TOUR_SECTION is outside 1..2"):
        parse_tour("DIMENSION : 2\nTOUR_SECTION\n1 3 -1\n")
    with pytest.raises(InstanceError, match="customer 9 is not in the instance"):
        parse_solution("solomon", "Route #1: 9\n", parse_instance("solomon", SOLOMON))


def test_line_numbers_count_only_line_breaks() -> None:
    """A form feed or \\x1c inside a line must not shift the reported line, as str.splitlines would."""
    text = "NAME : a\x0cb\nCOMMENT : x\x1cy\rDIMENSION : 2\r\nEDGE_WEIGHT_TYPE : EUC_2D\n"
    text += "NODE_COORD_SECTION\n1 0 0\n2 0 q\n"
    assert read_error("tsplib", text).line == 7
