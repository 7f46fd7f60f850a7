"""Batch studies of the UAAV closed loop through fmpy: a study file, its
runs (serially, on a local Dask cluster or an existing one), one row of
metrics per run, and the figures. See docs/batch.md."""

from .loop import ClosedLoop, LoopError
from .metrics import summarize
from .study import Study, StudyError, load, parse

__all__ = ["ClosedLoop", "LoopError", "Study", "StudyError", "load", "parse", "summarize"]
