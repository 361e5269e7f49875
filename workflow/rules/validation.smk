# Step 5: every model against DNS it was not fitted to (and against its own pulse).


rule pulse_check:
    input:
        pulse=f"{DNS}/pulse/{{input}}.nc",
        model=f"{ROM}/{{input}}.nc",
    output:
        f"{VAL}/pulse_{{input}}.nc",
    log:
        f"{LOGS}/validation/M{{mach}}/pulse_{{input}}.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        inputs=pulse_inputs,
    script:
        "../scripts/pulse_check.py"


rule bode:
    input:
        sine=sine_runs,
        model=f"{ROM}/{{input}}.nc",
    output:
        f"{VAL}/bode_{{input}}.nc",
    log:
        f"{LOGS}/validation/M{{mach}}/bode_{{input}}.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        omegas=[campaign.omega_value(config, w) for w in OMEGAS],
        fit_periods=config["sine"]["fit_periods"],
    script:
        "../scripts/bode.py"


rule maneuver_compare:
    input:
        dns=f"{DNS}/maneuver/{{name}}.nc",
        model=f"{ROM}/combined.nc",
    output:
        f"{VAL}/maneuver_{{name}}.nc",
    log:
        f"{LOGS}/validation/M{{mach}}/maneuver_{{name}}.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        inputs=maneuver_inputs,
    script:
        "../scripts/maneuver_compare.py"


rule rom_summary:
    input:
        unpack(summary_inputs),
    output:
        report(
            f"{TAB}/rom_summary.csv",
            caption=f"{CAPTION}/rom_summary.rst",
            category="Tables",
        ),
    log:
        f"{LOGS}/tables/rom_summary.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        machs=MACHS,
        inputs=INPUTS,
        maneuvers=MANEUVERS,
        thresholds=config["validation"],
    script:
        "../scripts/rom_summary.py"


rule campaign_cost:
    input:
        runs=dns_runs(),
    output:
        report(
            f"{TAB}/campaign_cost.csv",
            caption=f"{CAPTION}/campaign_cost.rst",
            category="Tables",
        ),
    log:
        f"{LOGS}/tables/campaign_cost.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        benchmarks=[benchmark_of(run) for run in dns_runs()],
    script:
        "../scripts/campaign_cost.py"


rule grid_convergence:
    input:
        pulses=expand(
            "results/grid_convergence/{grid}/pulse.nc",
            grid=campaign.grid_names(config),
        ),
    output:
        table=report(
            f"{TAB}/grid_convergence.csv",
            caption=f"{CAPTION}/grid_convergence.rst",
            category="Grid convergence",
        ),
        png=report(
            f"{FIG}/grid_convergence.png",
            caption=f"{CAPTION}/grid_convergence.rst",
            category="Grid convergence",
        ),
        pdf=f"{FIG}/grid_convergence.pdf",
    log:
        f"{LOGS}/tables/grid_convergence.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        grids=campaign.grid_names(config),
        fast_window=config["figures"]["fast_window"],
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/grid_convergence.py"


STEADY_STUDY = campaign.steady_study_name(config)  # stem of the steady table and figure


rule steady_lift:
    input:
        runs=expand(
            campaign.STEADY_RUN,
            grid=campaign.steady_grid_names(config),
            input=campaign.steady_labels(config),
        ),
    output:
        table=report(
            f"{TAB}/{STEADY_STUDY}.csv",
            caption=f"{CAPTION}/steady_lift.rst",
            category="Grid convergence",
        ),
        png=report(
            f"{FIG}/{STEADY_STUDY}.png",
            caption=f"{CAPTION}/steady_lift.rst",
            category="Grid convergence",
        ),
        pdf=f"{FIG}/{STEADY_STUDY}.pdf",
    log:
        f"{LOGS}/tables/{STEADY_STUDY}.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        grids=campaign.steady_grid_names(config),
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/steady_lift.py"


rule thickness_trend:
    input:
        tables=campaign.thickness_trend_tables(config),
    output:
        table=report(
            f"{TAB}/thickness_trend.csv",
            caption=f"{CAPTION}/thickness_trend.rst",
            category="Grid convergence",
        ),
        png=report(
            f"{FIG}/thickness_trend.png",
            caption=f"{CAPTION}/thickness_trend.rst",
            category="Grid convergence",
        ),
        pdf=f"{FIG}/thickness_trend.pdf",
    log:
        f"{LOGS}/tables/thickness_trend.log",
    conda:
        "../../envs/flexwing.yaml"
    params:
        target=campaign.thickness_trend_target(config),
        dpi=config["figures"]["dpi"],
    script:
        "../scripts/thickness_trend.py"
