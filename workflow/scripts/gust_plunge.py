"""Rule `gust_plunge`: the open-loop gust's lift against the plunge model driven by the gust's
velocity at mid-chord, h_dot = -v_g(x = c/2, t), and by its Sears-corrected equivalent
(validation.gust_plunge_equivalence), with the acceptance on the latter."""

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
        row.update({k: v for k, v in r.items() if not k.startswith("cl_")})
        row["tolerance_sears"] = validation.GUST_PLUNGE_NRMSE
        row["pass"] = bool(validation.within(r["nrmse_sears"], validation.GUST_PLUNGE_NRMSE))
        save_table(snakemake, pd.DataFrame([row]))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
