"""The page a run leaves beside its data: DIR/report.md and its figure DIR/report.png.

Markdown, readable on the repository host and in any editor: what ran, the
particle counts, the cost (steps, wall time, time step and PCG statistics), the
diagnostics per frame, and a figure of kinetic energy, maximum speed and
density error against time. A slump-flow run adds its test's readings (t500,
the spread at the end, whether and when the flow stopped) and its spread
against time; one handed over to the depth-averaged sheet (solver.sheet.handover)
adds the hand-over and the sheet's spread.
"""
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from solver.run import io  # noqa: E402


def write(folder, summary):
    """Write report.md and report.png for a run's summary dict into ``folder``."""
    diag = summary["diagnostics"]
    t = [d["time_s"] for d in diag]
    spread = _spread(summary)
    fig, axes = plt.subplots(1, 4 if spread else 3, figsize=(14.5 if spread else 11, 3.2), constrained_layout=True)
    for ax, key, label in zip(
        axes,
        ("kinetic_energy_J", "max_speed_m_s", "density_error_mean"),
        ("kinetic energy (J)", "max speed (m/s)", "mean interior density error"),
    ):
        ax.plot(t, [d[key] for d in diag], marker=".")
        ax.set_xlabel("t (s)")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    if spread:
        ax = axes[3]
        ax.plot(spread["t"], [1000 * d for d in spread["diameter_m"]], label="3D run")
        handed = _handover(summary)
        if handed:  # the depth-averaged sheet after the hand-over (solver.sheet.handover)
            ax.plot(handed["sheet"]["t"], [1000 * d for d in handed["sheet"]["diameter_m"]], ls="--", label="depth-averaged sheet")
            ax.legend(fontsize=8)
        ax.axhline(500, color="0.5", lw=0.8, ls="--")  # t500's circle
        ax.set_xlabel("t (s)")
        ax.set_ylabel("spread, EN 12350-8 diameter (mm)")
        ax.grid(alpha=0.3)
    io.write_figure_atomic(folder / "report.png", fig)
    plt.close(fig)
    sc, s = summary["scene"], summary
    lines = [
        f"# {sc['scene']['name'] or 'scc-sph run'}",
        "",
        sc["scene"]["description"],
        "",
        f"Status: **{s['status']}**" + (f": {s['diagnosis']}" if s["diagnosis"] else ""),
        "",
        "| quantity | value |",
        "|---|---|",
        f"| effects | {', '.join(s['effects']) or '(none)'} |",
        f"| particles | {s['particles']['fluid']} fluid, {s['particles']['wall']} wall |",
        f"| spacing r0, smoothing length h | {s['spacing_m']:.4g} m, {s['smoothing_length_m']:.4g} m |",
        f"| simulated time | {s['time_s']:.4g} s in {s['steps']} steps |",
        f"| wall time | {s['wall_time_s']:.1f} s |",
        f"| time step min / mean / max | {_g(s['dt_s']['min'])} / {_g(s['dt_s']['mean'])} / {_g(s['dt_s']['max'])} s |",
        f"| PCG iterations mean / max | {_g(s['pcg_iterations']['mean'])} / {s['pcg_iterations']['max']} |",
        *(_slump_rows(s) if spread else []),
        "",
        f"![kinetic energy, maximum speed{', density error and spread' if spread else ' and density error'} against time](report.png)",
        "",
        "| t (s) | step | wall time (s) | kinetic energy (J) | max speed (m/s) | density error mean / max | max pressure (Pa) |",
        "|---|---|---|---|---|---|---|",
    ]
    for d in diag:  # step and wall time per frame: the frames of older runs lack them
        wall = "—" if d.get("wall_time_s") is None else f"{d['wall_time_s']:.1f}"
        lines.append(
            f"| {d['time_s']:.4g} | {d.get('step', '—')} | {wall} | {d['kinetic_energy_J']:.4g} | "
            f"{d['max_speed_m_s']:.4g} | {d['density_error_mean']:.2e} / {d['density_error_max']:.2e} | {d['max_pressure_Pa']:.4g} |"
        )
    walls = " `walls.vtkhdf` (the walls that do not move)," if (folder / "walls.vtkhdf").exists() else ""
    lines += ["", f"The data: `particles.vtkhdf` (the frames; ParaView, pyvista),{walls} `summary.json`, `checkpoint.npz`.", ""]
    io.write_text_atomic(folder / "report.md", "\n".join(lines))


def _spread(summary):
    """A slump-flow run's spread series (solver.measure.slump.SlumpRecorder.summary), or None."""
    spread = summary.get("spread")
    return spread if spread and spread["t"] else None


def _slump_rows(s):
    """The slump-flow test's readings of a slump run's summary."""
    d1, d2, t500 = s.get("final_d1_m"), s.get("final_d2_m"), s["t500_s"]
    stop = (f"at {s['stop_time_s']:.3g} s (front below {1000 * s['stop_threshold_m_s']:g} mm/s)" if s["stopped"]
            else f"no (front speed threshold {1000 * s['stop_threshold_m_s']:g} mm/s)")
    return [
        f"| t500 (EN 12350-8: the front first touches the 500 mm circle) | {'never' if t500 is None else f'{t500:.3g} s'} |",
        f"| spread at the end, EN 12350-8's mean of two diameters | {1000 * s['final_spread_m']:.0f} mm"
        + (f" ({1000 * d1:.0f} and {1000 * d2:.0f} mm)" if d1 is not None and d2 is not None else "") + " |",
        f"| the flow stopped | {stop} |",
    ] + _handover_rows(s)


def _handover(summary):
    """The hand-over entry of a run that handed its flow over to the depth-averaged sheet, or None."""
    handed = summary.get("handover")
    return handed if handed and handed.get("time_s") is not None else None


def _handover_rows(s):
    h = _handover(s)
    if h is None:
        return []
    re = "—" if h["reynolds"] is None else f"{h['reynolds']:.2g}"
    return [
        f"| handed over to the depth-averaged sheet | at {h['time_s']:.4g} s: mean depth {1000 * h['mean_depth_m']:.1f} mm "
        f"({h['mean_depth_spacings']:.2f} spacings), aspect ratio {h['aspect_ratio']:.3f}, Reynolds number {re} |",
        f"| the sheet | {h['cells']} cells of {1000 * h['cell_m']:.3g} mm, to {h['end_s']:.4g} s, {h['wall_time_s']:.1f} s of wall; "
        f"its front less {1000 * h['front_offset_m']:.1f} mm (its excess at the hand-over) |",
    ]


def _g(value):
    return "—" if value is None else f"{value:.3g}"
