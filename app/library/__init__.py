"""The template library: problem types stored as data (templates/*.json), their loader and matching."""
