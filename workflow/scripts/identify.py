"""Rule `identify`: ERA on one pulse response -> the model of eq. 5 for that input."""

from _common import logged, read_pulse


def main(snakemake):
    from flexwing import rom, sysid

    with logged(snakemake.log[0]):
        ds = read_pulse(snakemake.input)
        options = dict(snakemake.params.sysid)
        order = options.pop("order", None)
        model = sysid.identify_pulse(ds, order=order, **options)
        print(
            f"{model.input} M={model.mach}: order {model.order} ({model.order_reason}); "
            f"C_W={model.C_W:.6g} C_Wdot={model.C_Wdot:.6g} C_Wddot={model.C_Wddot:.6g}"
        )
        for key, value in dict(model.diagnostics).items():
            print(f"  {key}: {value}")
        rom.save_model(model, snakemake.output[0])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821
