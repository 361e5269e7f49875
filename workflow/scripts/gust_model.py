"""Rule `gust_model`: the gust's lift identified from the open-loop gust run
(flexwing.sysid.gust.identify_gust, Kussner's form), the disturbance model of the control
tasks; the file holds the fitted series beside the model."""

import numpy as np
import xarray as xr
from _common import logged

from flexwing.disturbance import save_gust_model
from flexwing.dns.boundaries import Gust
from flexwing.sysid.gust import identify_gust


def main(snakemake):
    with logged(snakemake.log[0]):
        gust = Gust(**snakemake.params.gust)
        with xr.open_dataset(snakemake.input.gust) as ds:
            run = ds.load()
        t = np.asarray(run["time"].values, float)
        cl = np.asarray(run["cl"].values, float)
        v = gust.at_leading_edge(t)
        model = identify_gust(t, v, cl)
        attr = lambda name: {"units": "1", "long_name": name}  # noqa: E731
        data = xr.Dataset(
            {
                "v_gust": ("time", v, attr("gust velocity at the leading edge over U")),
                "cl_dns": ("time", cl, attr("lift coefficient, open-loop DNS")),
                "cl_model": ("time", model.response(t, v), attr("lift coefficient, gust model")),
            },
            coords={"time": ("time", t, {"units": "c/U", "long_name": "time"})},
        )
        attrs = {"mach": float(run.attrs["mach"]), "gust_run": str(snakemake.input.gust)}
        attrs.update({f"gust_{k}": float(val) for k, val in snakemake.params.gust.items()})
        save_gust_model(model, snakemake.output[0], data=data, attrs=attrs)
        print(f"gust model: gain {model.gain:.4f} ({model.info['gain_over_2pi']:.3f} of 2 pi), "
              f"weights {np.round(model.weights, 4)}, rates {np.round(model.rates, 4)} per c/U, "
              f"misfit {model.info['nrmse']:.2%}, psi against Kussner's at most "
              f"{model.info['psi_max_diff_kussner']:.3f} apart")  # fmt: skip


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
