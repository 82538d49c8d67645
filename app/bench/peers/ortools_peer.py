"""OR-Tools routing: PATH_CHEAPEST_ARC first solution, GUIDED_LOCAL_SEARCH, the time limit.

With time windows PATH_CHEAPEST_ARC finds no first solution at all on R101 or RC101 within 3 s (the
model accepts the best-known routes, so it is the strategy), so VRPTW starts from LOCAL_CHEAPEST_INSERTION,
which finds one on C101, R101 and RC101 within 1 s.

Arc costs are the integer distance matrix; a capacity dimension for CVRP; for VRPTW a time dimension
whose transit is travel time plus the service at the origin, with each client's window on its cumul.
The first-solution callback gives the time to first feasible (OR-Tools only accepts feasible ones).
"""

from __future__ import annotations

import time

from ortools.constraint_solver import pywrapcp, routing_enums_pb2

from app.bench.peers.base import Answer
from app.bench.problem import BenchProblem, bench_problem
from app.problem.spec import ProblemSpec


def run(spec: ProblemSpec, limit: float, seed: int) -> Answer:
    started = time.perf_counter()
    problem = bench_problem(spec)
    vehicles = 1 if problem.kind == "tsp" else problem.max_vehicles
    manager = pywrapcp.RoutingIndexManager(len(problem.labels), vehicles, problem.depot)
    routing = pywrapcp.RoutingModel(manager)
    distance = routing.RegisterTransitMatrix(problem.int_matrix.tolist())
    routing.SetArcCostEvaluatorOfAllVehicles(distance)
    if problem.capacity is not None:
        demand = routing.RegisterUnaryTransitVector(problem.demand.tolist())
        routing.AddDimensionWithVehicleCapacity(demand, 0, [problem.capacity] * vehicles, True, "Capacity")
    if problem.windows is not None:
        _add_time_dimension(routing, manager, problem, vehicles)

    found: list[float] = []
    routing.AddAtSolutionCallback(lambda: found.append(time.perf_counter() - started))
    params = pywrapcp.DefaultRoutingSearchParameters()
    first = "LOCAL_CHEAPEST_INSERTION" if problem.windows is not None else "PATH_CHEAPEST_ARC"
    params.first_solution_strategy = getattr(routing_enums_pb2.FirstSolutionStrategy, first)
    params.local_search_metaheuristic = routing_enums_pb2.LocalSearchMetaheuristic.GUIDED_LOCAL_SEARCH
    params.time_limit.FromMilliseconds(max(1, int(limit * 1000)))
    solution = routing.SolveWithParameters(params)

    routes: list[list[int]] = []
    if solution is not None:
        for v in range(vehicles):
            index = routing.Start(v)
            route = []
            index = solution.Value(routing.NextVar(index))
            while not routing.IsEnd(index):
                route.append(manager.IndexToNode(index))
                index = solution.Value(routing.NextVar(index))
            routes.append(route)
    return Answer(
        routes=problem.to_labels(routes),
        first_feasible_s=found[0] if found else None,
        notes={
            "search": f"{first} + GUIDED_LOCAL_SEARCH",
            "time_limit_s": limit,
            "solutions": len(found),
            "status": int(routing.status()),
            "claimed_cost": solution.ObjectiveValue() / problem.scale if solution is not None else None,
        },
    )


def _add_time_dimension(
    routing: pywrapcp.RoutingModel, manager: pywrapcp.RoutingIndexManager, p: BenchProblem, vehicles: int
) -> None:
    assert p.windows is not None
    transit = (p.duration + p.service[:, None]).tolist()
    evaluator = routing.RegisterTransitMatrix(transit)
    routing.AddDimension(evaluator, p.horizon, p.horizon, False, "Time")
    time_dim = routing.GetDimensionOrDie("Time")
    for node in p.clients:
        early, late = p.windows[node]
        time_dim.CumulVar(manager.NodeToIndex(node)).SetRange(early, late)
    for v in range(vehicles):
        time_dim.CumulVar(routing.Start(v)).SetRange(0, p.horizon)
        time_dim.CumulVar(routing.End(v)).SetRange(0, p.horizon)
