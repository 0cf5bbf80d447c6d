"""The `netspec` command line: check, info, simulate, render, lint, schema, diff, run, tune.

User mistakes print compiler-style diagnostics and exit 1, never a traceback; usage errors
exit 2 (argparse). Each command is a (name, add_arguments, handler) triple in `COMMANDS`;
options shared by several commands are argparse parent parsers; the run and tune defaults come
from `RunRequest` / `TuneRequest`. Heavy libraries load only in the commands that need them.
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
from .extras import require
from .run import DEFAULT_NETWORK, RunRequest
from .tune import TuneRequest

RUN = RunRequest()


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


# --- shared options ------------------------------------------------------------------------

def _parent(*adders) -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(add_help=False)
    for add in adders:
        add(p)
    return p


def _behaviour_option(p):
    p.add_argument("--behaviour", metavar="B", help="a behaviour of the network (input preset)")


def _param_option(p):
    p.add_argument("--param", dest="params", action="append", type=_assignment, default=[],
                   metavar="NAME=VALUE", help="override a network parameter")


def _scene_options(p):
    p.add_argument("--scene", default=RUN.scene, metavar="S",
                   help=f"flat, slope, ball_flat or ball_slope (default {RUN.scene})")
    p.add_argument("--slope-deg", type=float, default=RUN.slope_deg, metavar="D",
                   help=f"ramp angle for the slope scenes, 0-30 (default {RUN.slope_deg:g})")


# --- commands ------------------------------------------------------------------------------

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
    from .pipeline import load
    return load(path, params)


def _load_each(files, failed: list):
    """Yield (file, network) for each file that loads; print the diagnostics of the others."""
    for file in files:
        try:
            network = _load(file)
        except NetspecError as exc:
            _print_diagnostics(exc.diagnostics)
            failed.append(file)
            continue
        yield file, network


def _unknown_behaviour(net, name: str) -> Diagnostic:
    return Diagnostic("unknown-behaviour", f"--behaviour: network {net.name!r} has no behaviour "
                      f"{name!r}", None, hint=did_you_mean(name, net.behaviours)
                      or "it declares no behaviours")


def add_check(p):
    p.add_argument("files", nargs="+", metavar="FILE")


def cmd_check(args) -> int:
    failed: list = []
    for file, network in _load_each(args.files, failed):
        net = network.resolved
        kind = "module" if net.is_module else "network"
        print(f"{file}: ok ({kind} {net.name}: {len(net.neurons)} neurons, "
              f"{len(net.synapses)} synapses)")
    return 1 if failed else 0


def add_info(p):
    p.add_argument("file", metavar="FILE")
    p.add_argument("--json", action="store_true", help="print JSON")


def cmd_info(args) -> int:
    from .views.info import summary, text
    network = _load(args.file)
    print(json.dumps(summary(network), indent=2) if args.json else text(network))
    return 0


def add_simulate(p):
    p.add_argument("file", metavar="FILE")
    p.add_argument("--set", dest="sets", action="append", type=_assignment, default=[],
                   metavar="NEURON=VALUE", help="constant external input to a neuron")
    p.add_argument("--steps", type=_positive_int, required=True, metavar="N")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--plot", nargs="?", const="", default=None, metavar="NEURONS",
                   help="also write traces.png; optionally a comma-separated list of neurons")


def cmd_simulate(args) -> int:
    from .artifacts import atomic_write, manifest, write_json
    from .engine import Engine
    network = _load(args.file, dict(args.params))
    net = network.compile()
    inputs: dict[str, float] = {}
    behaviour = args.behaviour or net.default_behaviour
    problems = []
    if args.behaviour is not None and args.behaviour not in net.behaviours:
        problems.append(_unknown_behaviour(net, args.behaviour))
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
    if args.plot is not None:
        require("simulate --plot", "matplotlib")
    trace = Engine(net).run(args.steps, inputs=inputs)
    out = Path(args.out)

    def write_csv(fh):
        w = csv.writer(fh, lineterminator="\n")
        w.writerow(["step", *trace.names])
        for k, row in enumerate(trace.to_numpy().tolist()):
            w.writerow([k, *(repr(v) for v in row)])

    atomic_write(out / "traces.csv", write_csv)
    written = ["traces.csv"]
    if args.plot is not None:
        from .views.plots import plot_traces
        panels = _plot_panels(network, plot_names)
        title = f"{net.name}" + (f", behaviour {behaviour}" if behaviour else "")
        plot_traces(out / "traces.png", trace.to_numpy(), trace.names, panels, net.rate_hz,
                    title)
        written.append("traces.png")
    write_json(out / "manifest.json", manifest(
        network.path, command="simulate", behaviour=behaviour, inputs=inputs,
        parameters=network.parameters, steps=args.steps, files=written + ["manifest.json"]))
    print(f"wrote {', '.join(str(out / w) for w in written)} ({args.steps} steps, "
          f"{net.n} neurons)")
    return 0


def _plot_panels(network, chosen: list[str]) -> dict[str, list[str]]:
    """Neurons to plot, one panel per module (the paper's Figs. 3-5 for the beetle)."""
    if chosen:
        return {"output": chosen}
    panels: dict[str, list[str]] = {}
    for inst in network.resolved.instances:
        members = panels.setdefault(inst.module, [])
        if len(members) < 4:
            members.extend(v for v in inst.outputs.values() if v not in members)
            del members[4:]
    if not panels:
        named = [n.name for n in network.resolved.neurons if n.group is None]
        panels = {"output": named[:6]}
    return panels


def add_render(p):
    p.add_argument("file", metavar="FILE")
    p.add_argument("-o", "--output", required=True, metavar="OUT")
    p.add_argument("--expand", action="store_true", help="draw the neurons inside modules")
    p.add_argument("--weights", action="store_true", help="label synapses with their weights")


def cmd_render(args) -> int:
    from .views.render import FORMATS, RenderOptions, active_neurons, network_dot, render
    fmt = Path(args.output).suffix.lstrip(".").lower()
    if fmt not in FORMATS:
        raise NetspecError([Diagnostic("bad-format", f"-o {args.output}: unknown format "
                                       f"{fmt or '(none)'!r}; use .svg, .png, .pdf or .dot",
                                       None)])
    if fmt != "dot":
        require(f"rendering .{fmt}", "graphviz")
    network = _load(args.file)
    options = RenderOptions(expand=args.expand, weights=args.weights)
    if args.behaviour is not None:
        net = network.compile()
        if args.behaviour not in net.behaviours:
            raise NetspecError([_unknown_behaviour(net, args.behaviour)])
        options.active = active_neurons(net, dict(net.behaviours[args.behaviour]))
        options.title = f"{net.name}: behaviour {args.behaviour}"
    render(network_dot(network.resolved, options), args.output)
    print(f"wrote {args.output}")
    return 0


def cmd_lint(args) -> int:
    """Warnings never fail: exit 0 unless a file is invalid (then 1, as `check`)."""
    from .views.lint import lint
    failed: list = []
    for file, network in _load_each(args.files, failed):
        found = lint(network)
        _print_diagnostics(found)
        warnings = sum(1 for d in found if d.severity == "warning")
        print(f"{file}: {warnings} warning(s)")
    return 1 if failed else 0


def cmd_schema(args) -> int:
    from .lang.spec import json_schema
    print(json.dumps(json_schema(), indent=2))
    return 0


def add_diff(p):
    p.add_argument("a", metavar="A")
    p.add_argument("b", metavar="B")
    p.add_argument("-o", "--output", metavar="OUT", help="also draw B with the changes marked")
    p.add_argument("--expand", action="store_true", help="draw the neurons inside modules")


def cmd_diff(args) -> int:
    from .views.diff import diff_networks, format_changes, highlights
    a, b = _load(args.a), _load(args.b)
    changes = diff_networks(a.resolved, b.resolved)
    sys.stdout.write(format_changes(changes, args.a, args.b))
    if args.output:
        from .views.render import RenderOptions, network_dot, render
        if not args.output.endswith(".dot"):
            require("diff -o", "graphviz")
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


def add_run(p):
    p.add_argument("file", nargs="?", default=RUN.file, metavar="FILE",
                   help=f"network file, or a packaged network by name (default {DEFAULT_NETWORK})")
    p.add_argument("--duration", type=float, default=RUN.duration_s, metavar="SECONDS",
                   help=f"closed-loop time (default {RUN.duration_s:g})")
    p.add_argument("--seed", type=int, default=RUN.seed, metavar="K",
                   help="0 = nominal start; K > 0 perturbs the start (see docs/running.md)")
    p.add_argument("--out", metavar="DIR", help="a fresh directory (default runs/<time>-...)")
    p.add_argument("--video", metavar="OUT.mp4", help="also render a video (offscreen)")
    p.add_argument("--viewer", action="store_true", help="watch in MuJoCo's viewer (needs a "
                   "display)")
    p.add_argument("--overlay", metavar="FILE", help="parameter overlay written by netspec tune")


def _progress(total: float):
    def show(frac: float) -> None:
        filled = int(frac * 30)
        sys.stderr.write(f"\r  [{'#' * filled}{'.' * (30 - filled)}] {frac * 100:5.1f}%  "
                         f"{frac * total:6.1f}/{total:g} s simulated")
        sys.stderr.flush()
    return show


def cmd_run(args) -> int:
    from .run import run, summary
    request = RunRequest(file=args.file, behaviour=args.behaviour, scene=args.scene,
                         slope_deg=args.slope_deg, duration_s=args.duration, seed=args.seed,
                         out=args.out, video=args.video, viewer=args.viewer,
                         params=dict(args.params), overlay=args.overlay)
    tty = sys.stderr.isatty()
    try:
        outcome = run(request, progress=_progress(request.duration_s) if tty else None)
    finally:
        if tty:
            print(file=sys.stderr)
    print(summary(outcome))
    return 0


TUNE = TuneRequest(network="", behaviour="", out="")


def add_tune(p):
    p.add_argument("file", metavar="FILE")
    p.add_argument("--behaviour", required=True, metavar="B", help="the behaviour to tune")
    p.add_argument("--duration", type=float, default=TUNE.duration_s, metavar="SECONDS",
                   help=f"closed-loop time per trial (default {TUNE.duration_s:g})")
    p.add_argument("--seeds", default=",".join(map(str, TUNE.seeds)), metavar="K,K,...",
                   help="seeds scored per candidate")
    p.add_argument("--params", metavar="NAME,...", help="a subset of the tunable parameters")
    p.add_argument("--objective", choices=("distance", "ball"), default=None,
                   help="default: ball for ball scenes, distance otherwise")
    p.add_argument("--aggregate", choices=("min", "mean"), default=TUNE.aggregate)
    p.add_argument("--generations", type=_positive_int, default=TUNE.generations, metavar="G")
    p.add_argument("--popsize", type=_positive_int, default=TUNE.popsize, metavar="P")
    p.add_argument("--sigma", type=float, default=TUNE.sigma, help="initial step, in units of "
                   "each parameter's range")
    p.add_argument("--workers", type=_positive_int, default=TUNE.workers, metavar="N")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--resume", action="store_true", help="continue the search saved in DIR")


def cmd_tune(args) -> int:
    from .tune import tune
    try:
        seeds = tuple(int(k) for k in args.seeds.split(","))
    except ValueError:
        raise NetspecError([Diagnostic("bad-value", f"--seeds {args.seeds!r}: expected "
                                       "comma-separated whole numbers", None)]) from None
    request = TuneRequest(
        network=str(args.file), behaviour=args.behaviour, out=args.out, scene=args.scene,
        slope_deg=args.slope_deg, duration_s=args.duration, seeds=seeds,
        params=tuple(n.strip() for n in args.params.split(",")) if args.params else None,
        objective=args.objective, aggregate=args.aggregate, generations=args.generations,
        popsize=args.popsize, sigma=args.sigma, workers=args.workers, resume=args.resume)
    result = tune(request)
    print(f"best score {result['score']:.4f} after {result['generations']} generations; "
          f"overlay: {Path(args.out) / 'overlay.yaml'}")
    return 0


def add_examples(p):
    p.add_argument("dir", metavar="DIR", help="a new (or empty) directory")


def cmd_examples(args) -> int:
    from . import shipped
    try:
        written = shipped.copy_examples(args.dir)
    except FileExistsError as exc:
        raise NetspecError([Diagnostic("output-exists", f"examples {args.dir}: {exc}; nothing "
                                       "was copied", None)]) from None
    except OSError as exc:
        raise NetspecError([Diagnostic("output-unwritable", f"examples {args.dir}: cannot write "
                                       f"({exc.strerror})", None)]) from None
    print(f"copied {', '.join(str(w) for w in written)}; try: netspec run "
          f"{Path(args.dir) / 'networks' / 'dung_beetle.yaml'} --duration 10")
    return 0


def _nothing(p):
    pass


BEHAVIOUR = _parent(_behaviour_option)
PARAM = _parent(_param_option)
SCENE = _parent(_scene_options)

# name, help, parents, add_arguments, handler
COMMANDS = [
    ("check", "validate network or module files", [], add_check, cmd_check),
    ("info", "counts, inputs, motors and behaviours of a network", [], add_info, cmd_info),
    ("simulate", "step the network alone (no physics), write traces.csv",
     [BEHAVIOUR, PARAM], add_simulate, cmd_simulate),
    ("render", "draw the network (graphviz): .svg, .png, .pdf or .dot", [BEHAVIOUR],
     add_render, cmd_render),
    ("lint", "warnings for valid but likely wrong networks", [], add_check, cmd_lint),
    ("schema", "print the JSON Schema of the network format", [], _nothing, cmd_schema),
    ("diff", "semantic diff of two networks", [], add_diff, cmd_diff),
    ("run", "closed loop in MuJoCo: metrics, time series, plots, video",
     [BEHAVIOUR, SCENE, PARAM], add_run, cmd_run),
    ("tune", "CMA-ES over the network's tunable parameters; writes an overlay",
     [SCENE], add_tune, cmd_tune),
    ("examples", "copy the shipped networks, modules and robot models into DIR", [],
     add_examples, cmd_examples),
]


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="netspec", description="Declarative neural controllers for robots.")
    parser.add_argument("--version", action="version", version=f"netspec {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, help_text, parents, add, handler in COMMANDS:
        p = sub.add_parser(name, help=help_text, parents=parents)
        add(p)
        p.set_defaults(handler=handler)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from . import neurons
    for problem in neurons.plugin_errors():  # a broken plugin is reported, never fatal
        print(f"netspec: warning: {problem}", file=sys.stderr)
    try:
        return args.handler(args)
    except NetspecError as exc:
        _print_diagnostics(exc.diagnostics)
        return 1
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
