"""``report.md``: a sweep's figures in words and tables, with its plots; and the text that the
``sweep`` command prints at the end."""

from __future__ import annotations

import re
from typing import Any

AGREEMENT_RULE = (
    "A verdict *agrees with the truth* when the runtime's `success` equals the simulator's "
    "`sim_truth.goal_reached` at the end of the run (e-stop: the switch seated and snapped; "
    "peg-in-hole: the peg inserted). The "
    "truth, including the peak true contact force (the largest norm of the net contact "
    "force on the tool over the run, from MuJoCo's contacts, unfiltered; and the largest "
    "of one contact point), is recorded beside the run and never reaches the runtime."
)


def _fmt(value: Any, unit: str = "") -> str:
    if value is None:
        return "-"
    return f"{value:g}{' ' + unit if unit else ''}" if isinstance(value, float) else str(value)


def headline(report: dict[str, Any]) -> str:
    """The one paragraph both the terminal and ``report.md`` start with."""
    lo, hi = report["success_ci95"]
    return (f"{report['success']}/{report['runs']} succeeded (rate {_fmt(report['success_rate'])}, "
            f"95 % Wilson interval [{lo:g}, {hi:g}]); verdict agrees with truth in "
            f"{report['verdict_agrees_with_truth']}/{report['runs']}; cycle time median "
            f"{_fmt(report['cycle_time_s_median'], 's')}, "
            f"p95 {_fmt(report['cycle_time_s_p95'], 's')}; peak filtered force max "
            f"{_fmt(report['peak_force_n_max'], 'N')}, peak true net "
            f"contact force max {_fmt(report['peak_contact_force_n_max'], 'N')}")


def throughput(report: dict[str, Any]) -> str:
    """``12.3 episodes/min on 2 worker(s) (local processes) in the last invocation``, or,
    when it ran none (a resume with nothing left to run), that there is no such figure."""
    if report["episodes_per_min"] is None:
        return "no episode ran in the last invocation, so no throughput was measured"
    return (f"{_fmt(report['episodes_per_min'])} episodes/min on {report['workers']} "
            f"worker(s) ({report['backend']}) in the last invocation")


def disagreements(report: dict[str, Any]) -> list[str]:
    """One line per seed whose verdict disagrees with the truth."""
    out = []
    for r in report["rows"]:
        if not r["verdict_agrees_with_truth"]:
            verdict = "SUCCESS" if r["success"] else r["status"].upper()
            out.append(f"seed {r['seed']}: verdict {verdict} but truth: {r['truth']} "
                       f"({r['reason']})")
    return out


def code(text: str) -> str:
    """``text`` as a markdown code span: fenced by one backtick more than its longest run
    of them (a condition's text names a file, which may hold one)."""
    fence = "`" * (max(map(len, re.findall("`+", text)), default=0) + 1)
    pad = " " if text.startswith("`") or text.endswith("`") else ""
    return f"{fence}{pad}{text}{pad}{fence}"


def exit_counts(counts: dict[str, int]) -> str:
    """A state's exits, each with how often it was taken, as report.md and ``compare`` put
    them: ``Fz > 30 N`` 7, ``timeout 2 s`` 3 (each exit a code span)."""
    return ", ".join(f"{code(e)} {n}" for e, n in counts.items())


def varied_exits(report: dict[str, Any]) -> dict[str, dict[str, int]]:
    """The states that took more than one exit over the runs, with their counts."""
    exits: dict[str, dict[str, int]] = report["state_exits"]
    return {k: c for k, c in exits.items() if len(c) > 1}


def exits_lines(report: dict[str, Any]) -> list[str]:
    """The terminal's lines of the states left by more than one exit (a run that succeeded
    on a slower fallback shows there, not only in the cycle time)."""
    return [f"exits of {k} over {sum(c.values())} visits: "
            + ", ".join(f"'{e}' {n}" for e, n in c.items())
            for k, c in varied_exits(report).items()]


def exits_section(report: dict[str, Any]) -> list[str]:
    """The lines of ``## Exits per state``: each state that took more than one exit over
    the runs, with its counts; the states that always took the same one in one line, by
    name (their exit is in ``report.json``'s ``state_exits``)."""
    exits: dict[str, dict[str, int]] = report["state_exits"]
    varied = varied_exits(report)
    single = [k for k, c in exits.items() if len(c) == 1]
    lines = ["## Exits per state", ""]
    if varied:
        lines += ["States left by more than one exit over the runs (every visit counts, a "
                  "re-try each time), with how often each was taken:", ""]
        lines += [f"- {k} ({sum(c.values())} visits): {exit_counts(c)}"
                  for k, c in varied.items()]
        lines.append("")
    if single:
        lines.append(f"{'Every other' if varied else 'Every'} state took the same exit on every "
                     f"visit: {', '.join(single)} (`state_exits` in `report.json` names it).")
    elif not varied:
        lines.append("No state was entered.")
    return lines


def report_markdown(report: dict[str, Any], plots: list[str]) -> str:
    """The whole ``report.md``."""
    seeds = [r["seed"] for r in report["rows"]]
    span = f"{min(seeds)}..{max(seeds)}" if seeds else "none"
    lines = [
        f"# Sweep of `{report['task']}` ({report['file']})",
        "",
        f"{report['runs']} seeds ({span}); {throughput(report)}.",
        "",
        headline(report) + ".",
        "",
        AGREEMENT_RULE,
        "",
    ]
    if kept := report.get("damaged_summaries_kept"):
        lines += ["Damaged summaries kept aside by a resume (each seed then ran again):", ""]
        lines += [f"- `{k['file']}` (seed {k['seed']}): {k['problem']}"
                  + (f"; its run's traces beside it: "
                     f"{', '.join(f'`{t}`' for t in k['traces'])}" if k.get("traces") else "")
                  for k in kept]
        lines.append("")
    if report["varied_uncertainties"]:
        lines += ["Uncertainties overridden for this sweep (`--vary`):", ""]
        lines += [f"- `{k}`: {v}" for k, v in report["varied_uncertainties"].items()]
        lines.append("")
    c = report["confusion"]
    lines += [
        "## Verdict versus truth", "",
        "| verdict \\ truth | assembled | not assembled |", "| --- | ---: | ---: |",
        f"| success | {c['success']['assembled']} | {c['success']['not_assembled']} |",
        f"| failure | {c['failure']['assembled']} | {c['failure']['not_assembled']} |", "",
    ]
    bad = disagreements(report)
    lines += (["Seeds whose verdict disagrees with the truth:", ""]
              + [f"- {b}" for b in bad] if bad else ["Every verdict agrees with the truth."])
    lines += [
        "", "## Figures", "", "| figure | value |", "| --- | ---: |",
        f"| success rate | {_fmt(report['success_rate'])} |",
        f"| 95 % Wilson interval | [{report['success_ci95'][0]:g}, "
        f"{report['success_ci95'][1]:g}] |",
        f"| cycle time median (successful runs) | {_fmt(report['cycle_time_s_median'], 's')} |",
        f"| cycle time p95 | {_fmt(report['cycle_time_s_p95'], 's')} |",
        f"| peak filtered wrist force, median / max | {_fmt(report['peak_force_n_median'], 'N')}"
        f" / {_fmt(report['peak_force_n_max'], 'N')} |",
        f"| peak true net contact force on the tool, median / max | "
        f"{_fmt(report['peak_contact_force_n_median'], 'N')} / "
        f"{_fmt(report['peak_contact_force_n_max'], 'N')} |",
        f"| peak true force of one contact point, median / max | "
        f"{_fmt(report.get('peak_point_contact_force_n_median'), 'N')} / "
        f"{_fmt(report.get('peak_point_contact_force_n_max'), 'N')} |",
        f"| episodes per minute | {_fmt(report['episodes_per_min'])} |", "",
        "## Time per state", "", "| state | mean time [s] |", "| --- | ---: |",
    ]
    lines += [f"| {k} | {v:.3f} |" for k, v in report["state_time_s_mean"].items()]
    lines += ["", *exits_section(report), "", "## Failure reasons", ""]
    if report["failure_reasons"]:
        lines += ["| runs | reason |", "| ---: | --- |"]
        lines += [f"| {n} | {k} |" for k, n in report["failure_reasons"].items()]
    else:
        lines.append("No run failed.")
    lines += ["", "## Plots", ""]
    lines += [f"![{p.removesuffix('.png')}]({p})" for p in plots]
    lines += ["", "Each run's summary is in `runs/<seed>/summary.json`; every figure above is "
              "in `report.json`.", ""]
    return "\n".join(lines)
