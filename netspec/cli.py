"""The `netspec` command line: check, info, simulate.

User mistakes print compiler-style diagnostics and exit 1, never a traceback; usage errors
exit 2 (argparse). Heavy libraries load only in the commands that need them.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from . import __version__
from .diagnostics import Diagnostic, NetspecError, did_you_mean, format_diagnostic


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # exit 2 with the usage line, as argparse does
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


def _assignment(text: str) -> tuple[str, float]:
    name, sep, value = text.partition("=")
    if not sep or not name:
        raise argparse.ArgumentTypeError(f"expected NAME=VALUE, got {text!r}")
    try:
        number = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: {value!r} is not a number") from None
    if not math.isfinite(number):
        raise argparse.ArgumentTypeError(f"{text!r}: value must be finite")
    return name.strip(), number


def _positive_int(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 0 or value > 10_000_000:
        raise argparse.ArgumentTypeError(f"steps must be between 0 and 10000000, got {value}")
    return value


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="netspec", description="Declarative neural controllers for robots.")
    parser.add_argument("--version", action="version", version=f"netspec {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True

    p = sub.add_parser("check", help="validate network or module files")
    p.add_argument("files", nargs="+", metavar="FILE")

    p = sub.add_parser("info", help="counts, inputs, motors and behaviours of a network")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--json", action="store_true", help="print JSON")

    p = sub.add_parser("simulate", help="step the network alone (no physics), write traces.csv")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--behaviour", metavar="B", help="a behaviour of the network (input preset)")
    p.add_argument("--set", dest="sets", action="append", type=_assignment, default=[],
                   metavar="NEURON=VALUE", help="constant external input to a neuron")
    p.add_argument("--param", dest="params", action="append", type=_assignment, default=[],
                   metavar="NAME=VALUE", help="override a network parameter")
    p.add_argument("--steps", type=_positive_int, required=True, metavar="N")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--plot", nargs="?", const="", default=None, metavar="NEURONS",
                   help="also write traces.png; optionally a comma-separated list of neurons")

    p = sub.add_parser("render", help="draw the network (graphviz): .svg, .png, .pdf or .dot")
    p.add_argument("file", metavar="FILE")
    p.add_argument("-o", "--output", required=True, metavar="OUT")
    p.add_argument("--expand", action="store_true", help="draw the neurons inside modules")
    p.add_argument("--weights", action="store_true", help="label synapses with their weights")
    p.add_argument("--behaviour", metavar="B", help="grey out what is inactive in behaviour B")

    p = sub.add_parser("lint", help="warnings for valid but likely wrong networks")
    p.add_argument("files", nargs="+", metavar="FILE")

    sub.add_parser("schema", help="print the JSON Schema of the network format")

    p = sub.add_parser("diff", help="semantic diff of two networks")
    p.add_argument("a", metavar="A")
    p.add_argument("b", metavar="B")
    p.add_argument("-o", "--output", metavar="OUT", help="also draw B with the changes marked")
    p.add_argument("--expand", action="store_true", help="draw the neurons inside modules")

    p = sub.add_parser("run", help="closed loop in MuJoCo: metrics, time series, plots, video")
    p.add_argument("file", nargs="?", default=DEFAULT_NETWORK, metavar="FILE",
                   help=f"network file (default {DEFAULT_NETWORK})")
    p.add_argument("--behaviour", metavar="B", help="default: the network's default_behaviour")
    p.add_argument("--scene", default="flat", metavar="S",
                   help="flat, slope, ball_flat or ball_slope (default flat)")
    p.add_argument("--slope-deg", type=float, default=15.0, metavar="D",
                   help="ramp angle for the slope scenes, 0-30 (default 15)")
    p.add_argument("--duration", type=float, default=120.0, metavar="SECONDS")
    p.add_argument("--seed", type=int, default=0, metavar="K",
                   help="0 = nominal start; K > 0 perturbs the start (see docs/running.md)")
    p.add_argument("--out", metavar="DIR", help="a fresh directory (default runs/<time>-...)")
    p.add_argument("--video", metavar="OUT.mp4", help="also render a video (offscreen)")
    p.add_argument("--viewer", action="store_true", help="watch in MuJoCo's viewer (needs a "
                   "display)")
    p.add_argument("--param", dest="params", action="append", type=_assignment, default=[],
                   metavar="NAME=VALUE", help="override a network parameter")
    p.add_argument("--overlay", metavar="FILE", help="parameter overlay written by netspec tune")

    p = sub.add_parser("tune", help="CMA-ES over the network's tunable parameters; writes an "
                       "overlay")
    p.add_argument("file", metavar="FILE")
    p.add_argument("--behaviour", required=True, metavar="B")
    p.add_argument("--scene", default="flat", metavar="S")
    p.add_argument("--slope-deg", type=float, default=15.0, metavar="D")
    p.add_argument("--duration", type=float, default=60.0, metavar="SECONDS")
    p.add_argument("--seeds", default="0,1", metavar="K,K,...", help="seeds scored per candidate")
    p.add_argument("--params", metavar="NAME,...", help="a subset of the tunable parameters")
    p.add_argument("--objective", choices=("distance", "ball"), default=None,
                   help="default: ball for ball scenes, distance otherwise")
    p.add_argument("--aggregate", choices=("min", "mean"), default="min")
    p.add_argument("--generations", type=_positive_int, default=10, metavar="G")
    p.add_argument("--popsize", type=_positive_int, default=8, metavar="P")
    p.add_argument("--sigma", type=float, default=0.1, help="initial step, in units of each "
                   "parameter's range")
    p.add_argument("--workers", type=_positive_int, default=2, metavar="N")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--resume", action="store_true", help="continue the search saved in DIR")
    return parser


DEFAULT_NETWORK = "networks/dung_beetle.yaml"


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        commands = {"check": cmd_check, "info": cmd_info, "simulate": cmd_simulate,
                    "render": cmd_render, "lint": cmd_lint, "schema": cmd_schema,
                    "diff": cmd_diff, "run": cmd_run, "tune": cmd_tune}
        return commands[args.command](args)
    except NetspecError as exc:
        _print_diagnostics(exc.diagnostics)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


def _print_diagnostics(diagnostics: Sequence[Diagnostic]) -> None:
    cache: dict[str, list[str]] = {}
    for d in diagnostics:
        if d.span is not None and d.span.file not in cache:
            try:
                cache[d.span.file] = Path(d.span.file).read_text("utf-8",
                                                                 errors="replace").splitlines()
            except OSError:
                cache[d.span.file] = []
        print(format_diagnostic(d, cache), file=sys.stderr)


def _load(path: str, params=None):
    from .load import load
    return load(path, params)


def _load_each(files, failed: list):
    """Yield (file, loaded) for each file that loads; print the diagnostics of the others."""
    for file in files:
        try:
            loaded = _load(file)
        except NetspecError as exc:
            _print_diagnostics(exc.diagnostics)
            failed.append(file)
            continue
        yield file, loaded


def cmd_check(args) -> int:
    failed: list = []
    for file, loaded in _load_each(args.files, failed):
        net = loaded.resolved
        kind = "module" if net.is_module else "network"
        print(f"{file}: ok ({kind} {net.name}: {len(net.neurons)} neurons, "
              f"{len(net.synapses)} synapses)")
    return 1 if failed else 0


def cmd_info(args) -> int:
    from .graph import summary
    loaded = _load(args.file)
    info = summary(loaded.resolved, loaded.graph)
    if args.json:
        print(json.dumps(info, indent=2))
        return 0
    print(f"{info['name']} ({info['file']}), {info['rate_hz']:g} Hz")
    print(f"  neurons:    {info['neurons']}  "
          + ", ".join(f"{k} {v}" for k, v in info["neuron_types"].items()))
    print(f"  synapses:   {info['synapses']} ({info['zero_delay_synapses']} zero-delay)")
    inst = ", ".join(f"{k} x{v}" for k, v in info["instances"].items()) or "none"
    print(f"  instances:  {inst}")
    print(f"  parameters: {len(info['parameters'])}")
    print(f"  inputs:     {', '.join(info['inputs']) or 'none'}")
    print(f"  motors:     {', '.join(info['motors']) or 'none'}")
    default = info["default_behaviour"]
    behs = [b + (" (default)" if b == default else "") for b in info["behaviours"]]
    print(f"  behaviours: {', '.join(behs) or 'none'}")
    robot = loaded.resolved.robot
    if robot is not None:
        import os
        where = os.path.relpath(robot.model_dir)
        print(f"  robot:      {where} ({len(robot.motors)} motors, signals: "
              f"{', '.join(s.name for s in robot.signals) or 'none'})")
    for sw in loaded.resolved.switches:
        cond = f"> {sw.above:g}" if sw.above is not None else f"< {sw.below:g}"
        print(f"  switch:     {sw.source} -> {sw.target} when {sw.signal} {cond} for "
              f"{sw.for_steps} steps")
    return 0


def cmd_simulate(args) -> int:
    from .engine import Engine
    from .outputs import atomic_write, manifest, write_json
    params = dict(args.params)
    loaded = _load(args.file, params)
    net = loaded.compiled
    inputs: dict[str, float] = {}
    behaviour = args.behaviour or net.default_behaviour
    problems = []
    if args.behaviour is not None and args.behaviour not in net.behaviours:
        problems.append(Diagnostic("unknown-behaviour", f"--behaviour: network {net.name!r} has "
                                   f"no behaviour {args.behaviour!r}", None,
                                   hint=did_you_mean(args.behaviour, net.behaviours)
                                   or "it declares no behaviours"))
    elif behaviour is not None:
        inputs.update(net.behaviours[behaviour])
    for name, value in args.sets:
        if name not in net.index:
            problems.append(Diagnostic("unknown-neuron", f"--set: no neuron named {name!r}",
                                       None, hint=did_you_mean(name, net.names)))
        inputs[name] = value
    plot_names: list[str] = []
    if args.plot:
        for name in [s.strip() for s in args.plot.split(",") if s.strip()]:
            if name not in net.index:
                problems.append(Diagnostic("unknown-neuron", f"--plot: no neuron named {name!r}",
                                           None, hint=did_you_mean(name, net.names)))
            plot_names.append(name)
    if problems:
        raise NetspecError(problems)
    engine = Engine(net, inputs=inputs)
    trace = engine.run(args.steps)
    names = [net.names[i] for i in net.declared]
    out = Path(args.out)

    def write_csv(fh):
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["step", *names])
        for k, row in enumerate(trace.tolist()):
            w.writerow([k, *(repr(v) for v in row)])

    atomic_write(out / "traces.csv", write_csv)
    written = ["traces.csv"]
    if args.plot is not None:
        from .plots import plot_traces
        panels = _plot_panels(loaded, plot_names)
        title = f"{net.name}" + (f", behaviour {behaviour}" if behaviour else "")
        plot_traces(out / "traces.png", trace, names, panels, net.rate_hz, title)
        written.append("traces.png")
    write_json(out / "manifest.json", manifest(
        args.file, command="simulate", behaviour=behaviour, inputs=inputs,
        parameters={p.name: p.value for p in loaded.resolved.parameters}, steps=args.steps,
        files=written + ["manifest.json"]))
    print(f"wrote {', '.join(str(out / w) for w in written)} ({args.steps} steps, "
          f"{len(names)} neurons)")
    return 0


def cmd_render(args) -> int:
    from .render import FORMATS, RenderOptions, active_neurons, network_dot, render
    fmt = Path(args.output).suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise NetspecError([Diagnostic("bad-format", f"-o {args.output}: unknown format "
                                       f"{fmt or '(none)'!r}; use .svg, .png, .pdf or .dot",
                                       None)])
    loaded = _load(args.file)
    options = RenderOptions(expand=args.expand, weights=args.weights)
    if args.behaviour is not None:
        net = loaded.compiled
        if args.behaviour not in net.behaviours:
            raise NetspecError([Diagnostic(
                "unknown-behaviour", f"--behaviour: network {net.name!r} has no behaviour "
                f"{args.behaviour!r}", None, hint=did_you_mean(args.behaviour, net.behaviours)
                or "it declares no behaviours")])
        options.active = active_neurons(loaded.resolved, net, dict(net.behaviours[args.behaviour]))
        options.title = f"{net.name}: behaviour {args.behaviour}"
    render(network_dot(loaded.resolved, options), args.output)
    print(f"wrote {args.output}")
    return 0


def cmd_lint(args) -> int:
    """Warnings never fail: exit 0 unless a file is invalid (then 1, as `check`)."""
    from .lint import lint
    failed: list = []
    for file, loaded in _load_each(args.files, failed):
        found = lint(loaded)
        _print_diagnostics(found)
        warnings = sum(1 for d in found if d.severity == "warning")
        print(f"{file}: {warnings} warning(s)")
    return 1 if failed else 0


def cmd_schema(args) -> int:
    from .spec import json_schema
    print(json.dumps(json_schema(), indent=2))
    return 0


def cmd_diff(args) -> int:
    from .diff import diff_networks, format_changes, highlights
    a, b = _load(args.a), _load(args.b)
    changes = diff_networks(a.resolved, b.resolved)
    sys.stdout.write(format_changes(changes, args.a, args.b))
    if args.output:
        from .render import RenderOptions, network_dot, render
        nodes, edges, removed = highlights(a.resolved, b.resolved, changes)
        counts = {op: sum(1 for c in changes if c.op == op) for op in "+-~"}
        title = (f"{Path(args.a).name} -> {Path(args.b).name}: {counts['+']} added (green), "
                 f"{counts['-']} removed (red), {counts['~']} changed (orange)")
        options = RenderOptions(expand=args.expand, weights=True, title=title,
                                highlight_nodes=nodes, highlight_edges=edges,
                                extra_edges=removed)
        render(network_dot(b.resolved, options), args.output)
        print(f"wrote {args.output}")
    return 0


def cmd_run(args) -> int:
    from .runio import run_command
    return run_command(args, _load)


def cmd_tune(args) -> int:
    from .sim import RunConfig, check_config
    from .tune import TuneJob, plan, run_tune
    loaded = _load(args.file)
    names, lo, hi = plan(loaded, [n.strip() for n in args.params.split(",")]
                         if args.params else None)
    try:
        seeds = tuple(int(k) for k in args.seeds.split(","))
    except ValueError:
        raise NetspecError([Diagnostic("bad-value", f"--seeds {args.seeds!r}: expected "
                                       "comma-separated whole numbers", None)]) from None
    check_config(loaded, RunConfig(behaviour=args.behaviour, scene=args.scene,
                                   slope_deg=args.slope_deg, duration_s=args.duration))
    objective = args.objective or ("ball" if args.scene.startswith("ball") else "distance")
    job = TuneJob(str(args.file), tuple(names), tuple(lo), tuple(hi), args.behaviour,
                  args.scene, args.slope_deg, args.duration, seeds, objective, args.aggregate)
    values = {p.name: p.value for p in loaded.resolved.parameters}
    result = run_tune(job, [values[n] for n in names], Path(args.out), args.generations,
                      args.popsize, args.sigma, args.workers, args.resume)
    print(f"best score {result['score']:.4f} after {result['generations']} generations; "
          f"overlay: {Path(args.out) / 'overlay.yaml'}")
    return 0


def _plot_panels(loaded, chosen: list[str]) -> dict[str, list[str]]:
    """Neurons to plot, one panel per module (the paper's Figs. 3-5 for the beetle)."""
    if chosen:
        return {"output": chosen}
    panels: dict[str, list[str]] = {}
    for inst in loaded.resolved.instances:
        members = panels.setdefault(inst.module, [])
        if len(members) < 4:
            members.extend(v for v in inst.outputs.values() if v not in members)
            del members[4:]
    if not panels:
        named = [n.name for n in loaded.resolved.neurons if n.group is None]
        panels = {"output": named[:6]}
    return panels


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
