"""The excitation comparison's Dataset is xarray's concatenation of the two excitations' Datasets."""

from __future__ import annotations

import pytest
import xarray as xr

import railfw
from railfw.studies import comparison


def _concatenated(parts):
    return xr.concat(parts, dim="excitation", data_vars="all", coords="minimal", compat="override",
                     combine_attrs="override", join="exact")


@pytest.mark.parametrize("rail", ["uic60_double", "uic60_lateral"])  # one output group (multiple beam) or none
def test_stacked_parts_are_identical_to_their_concatenation(rail, monkeypatch):
    seen = []
    stacked = comparison._stacked

    def spy(parts):
        fast = stacked(parts)
        seen.append((None if fast is None else fast.copy(deep=True), _concatenated(parts)))
        return fast  # the study goes on to merge the variables' attributes

    monkeypatch.setattr(comparison, "_stacked", spy)
    railfw.run_study(railfw.compose(["study=excitation_comparison", f"rail={rail}", "frequency.num=40",
                                     "track.num_supports=60", "n_jobs=1"]))
    [(fast, reference)] = seen
    assert fast is not None and fast.identical(reference)
    assert list(fast.data_vars) == list(reference.data_vars) and list(fast.coords) == list(reference.coords)


def test_parts_that_differ_are_left_to_xarray():
    a = xr.Dataset({"x": ("frequency", [1.0, 2.0])}, coords={"frequency": [10.0, 20.0]})
    assert comparison._stacked([a, a.rename({"x": "y"})]) is None  # other variables
    assert comparison._stacked([a, a.assign_coords(frequency=[10.0, 30.0])]) is None  # other frequencies
    assert comparison._stacked([a, a.isel(frequency=[0])]) is None  # other sizes
    assert comparison._stacked([a, a])["x"].dims == ("excitation", "frequency")
