"""The problem model: ProblemSpec, the constraint vocabulary and distance metrics."""

from app.problem.spec import Location, Metric, Objective, ProblemSpec, RouteEnds, RoutesSpec

__all__ = ["Location", "Metric", "Objective", "ProblemSpec", "RouteEnds", "RoutesSpec"]
