"""Rule `gust_plunge`: the open-loop gust's lift against the plunge model driven by the gust's
velocity at mid-chord, h_dot = -v_g(x = c/2, t) (validation.gust_plunge_equivalence)."""

import pandas as pd
import xarray as xr
from _common import logged, save_table

from flexwing import rom, validation
from flexwing.dns.boundaries import Gust


def main(snakemake):
    with logged(snakemake.log[0]):
        plunge = rom.load_model(snakemake.input.plunge)
        with xr.open_dataset(snakemake.input.gust) as ds:
            t, cl = ds["time"].values, ds["cl"].values
            mach = float(ds.attrs["mach"])
        gust = Gust(**snakemake.params.gust)
        v = gust.v(0.5, t)
        r = validation.gust_plunge_equivalence(t, cl, v, plunge)
        row = {"mach": mach, "amplitude": gust.amplitude, "length": gust.length}
        row.update({k: v for k, v in r.items() if k != "cl_plunge"})
        save_table(snakemake, pd.DataFrame([row]))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
