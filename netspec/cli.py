"""The `netspec` command line: check, info, simulate, render, lint, schema, diff, run, tune.

User mistakes print compiler-style diagnostics and exit 1, never a traceback; usage errors
exit 2 (argparse). Each command is a (name, add_arguments, handler) triple in `COMMANDS`;
options shared by several commands are argparse parent parsers; the run and tune defaults come
from `RunRequest` / `TuneRequest`. Heavy libraries load only in the commands that need them.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Sequence
from pathlib import Path

from . import __version__
from .diagnostics import MAX_SHOWN, Diagnostic, NetspecError, did_you_mean, format_diagnostic
from .extras import require
from .run import RunRequest
from .tune import TuneRequest

RUN = RunRequest()


class _Parser(argparse.ArgumentParser):
    def error(self, message: str):  # exit 2 with the usage line, as argparse does
        self.print_usage(sys.stderr)
        self.exit(2, f"{self.prog}: error: {message}\n")


class _Help(argparse.ArgumentDefaultsHelpFormatter, argparse.RawDescriptionHelpFormatter):
    """Defaults shown after an option's help (when it has a real one); examples as written."""

    def _get_help_string(self, action):
        if action.default in (None, False, [], argparse.SUPPRESS) or "default" in (
                action.help or ""):
            return action.help
        return super()._get_help_string(action)


EXAMPLES = {
    "check": "netspec check networks/dung_beetle.yaml\nnetspec check dung_beetle "
             "--format github      # a packaged network; CI annotations",
    "info": "netspec info dung_beetle\nnetspec info networks/so2_oscillator.yaml --json",
    "simulate": "netspec simulate dung_beetle --behaviour forward_walking --steps 300 "
                "--out out/sim --plot\nnetspec simulate so2_oscillator --param MI=0.1 "
                "--steps 200 --out out/fast",
    "render": "netspec render dung_beetle -o beetle.svg\nnetspec render dung_beetle -o "
              "walk.svg --behaviour forward_walking --expand --weights",
    "lint": "netspec lint networks/vrn_gain_demo.yaml",
    "schema": "netspec schema > netspec.schema.json",
    "diff": "netspec diff so2_oscillator my_oscillator.yaml -o changes.svg",
    "run": "netspec run                                     # the beetle walks, 120 s\n"
           "netspec run --behaviour ball_rolling_flat --scene ball_slope --slope-deg 15 "
           "--duration 180 --out out/b15 --video out/b15.mp4",
    "tune": "netspec tune dung_beetle --behaviour forward_walking --duration 60 --seeds 0,1 "
            "--params g_walk_BC_front --generations 6 --out out/tune",
    "examples": "netspec examples mynets && netspec run mynets/networks/dung_beetle.yaml",
    "experiment": "netspec experiment experiments/walking.yaml --out out/walking --workers 2",
    "completion": "netspec completion bash > ~/.local/share/bash-completion/completions/netspec",
}

# diagnostics about the command line itself (no file position): usage errors, exit 2
USAGE_CODES = {"bad-value", "bad-format", "unknown-behaviour", "unknown-scene", "unknown-neuron",
               "unknown-parameter", "bad-option"}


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


def _whole(lo: int, hi: int):
    """An argparse type: a whole number in [lo, hi] (a bad value is a usage error, exit 2)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        if not lo <= value <= hi:
            raise argparse.ArgumentTypeError(f"must be between {lo} and {hi}, got {value}")
        return value
    parse.__name__ = "whole number"
    return parse


def _number(lo: float, hi: float, *, open_low: bool = False):
    """An argparse type: a finite number in [lo, hi] (or (lo, hi] with open_low)."""
    def parse(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
        if not math.isfinite(value) or value > hi or value < lo or (open_low and value == lo):
            where = f"({lo:g}, {hi:g}]" if open_low else f"[{lo:g}, {hi:g}]"
            raise argparse.ArgumentTypeError(f"must be in {where}, got {text}")
        return value
    parse.__name__ = "number"
    return parse


def _slope_list(text: str) -> tuple[float, ...]:
    one = _number(0, 30)
    values = tuple(one(x) for x in text.split(","))
    if len(values) > 30:
        raise argparse.ArgumentTypeError("at most 30 ramp angles")
    return values


def _seed_list(text: str) -> tuple[int, ...]:
    try:
        seeds = tuple(int(k) for k in text.split(","))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected comma-separated whole numbers, got "
                                         f"{text!r}") from None
    if not seeds or any(k < 0 for k in seeds) or len(seeds) > 1000:
        raise argparse.ArgumentTypeError(f"seeds are 1 to 1000 whole numbers >= 0, got {text!r}")
    return seeds


STEPS = _whole(0, 10_000_000)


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
                   help="flat, slope, ball_flat or ball_slope")
    p.add_argument("--slope-deg", type=_number(0, 30), default=RUN.slope_deg, metavar="D",
                   help="ramp angle for the slope scenes, 0-30")


# --- commands ------------------------------------------------------------------------------

def _print_diagnostics(diagnostics: Sequence[Diagnostic], stream=None, dropped: int = 0
                       ) -> None:
    """The first MAX_SHOWN diagnostics, compiler-style, then how many more there were; source
    lines come from the same bounded reader as the files themselves."""
    from .lang.source import read_bytes
    stream = stream or sys.stderr
    cache: dict[str, list[str]] = {}
    for d in diagnostics[:MAX_SHOWN]:
        if d.span is not None and d.span.file not in cache:
            try:
                cache[d.span.file] = read_bytes(d.span.file).decode(
                    "utf-8", errors="replace").splitlines()
            except NetspecError:
                cache[d.span.file] = []
        print(format_diagnostic(d, cache), file=stream)
    more = len(diagnostics) - MAX_SHOWN + dropped
    if more > 0:
        print(f"... and {more} more", file=stream)


def _load(path: str, params=None):
    from .pipeline import load
    return load(path, params)


def _load_each(files, failed: list):
    """Yield (file, network) for each file that loads; print the diagnostics of the others."""
    for file in files:
        try:
            network = _load(file)
        except NetspecError as exc:
            _print_diagnostics(exc.diagnostics, dropped=exc.dropped)
            failed.append(file)
            continue
        yield file, network


def _unknown_behaviour(net, name: str) -> Diagnostic:
    return Diagnostic("unknown-behaviour", f"--behaviour: network {net.name!r} has no behaviour "
                      f"{name!r}", None, hint=did_you_mean(name, net.behaviours)
                      or "it declares no behaviours")


def add_files(p):
    p.add_argument("files", nargs="+", metavar="FILE",
                   help="network or module files, or packaged networks by name")


def add_check(p):
    add_files(p)
    p.add_argument("--format", choices=("text", "json", "github"), default="text",
                   help="text: compiler-style; json: one record per problem on stdout; "
                        "github: ::error annotations for GitHub Actions")


def _record(d: Diagnostic) -> dict:
    return {"file": d.file, "line": d.line, "col": d.col, "severity": d.severity,
            "code": d.code, "message": d.message, "path": d.path or None, "hint": d.hint}


def _github(d: Diagnostic) -> str:
    def esc(text: str, prop: bool = False) -> str:
        text = text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")
        return text.replace(":", "%3A").replace(",", "%2C") if prop else text
    where = ""
    if d.span is not None:
        where = f" file={esc(d.file, True)},line={d.line},col={d.col}"
    kind = "error" if d.severity == "error" else ("warning" if d.severity == "warning"
                                                  else "notice")
    message = f"[{d.code}] {d.message}" + (f" ({d.hint})" if d.hint else "")
    return f"::{kind}{where},title=netspec {esc(d.code, True)}::{esc(message)}" \
        if where else f"::{kind} title=netspec {esc(d.code, True)}::{esc(message)}"


def cmd_check(args) -> int:
    from .pipeline import load
    failed, records = [], []
    for file in args.files:
        try:
            network = load(file)
        except NetspecError as exc:
            failed.append(file)
            if args.format == "text":
                _print_diagnostics(exc.diagnostics, dropped=exc.dropped)
            elif args.format == "github":
                for d in exc.diagnostics:
                    print(_github(d))
            records += [_record(d) for d in exc.diagnostics]
            continue
        net = network.resolved
        if args.format == "text":
            kind = "module" if net.is_module else "network"
            print(f"{file}: ok ({kind} {net.name}: {len(net.neurons)} neurons, "
                  f"{len(net.synapses)} synapses)")
    if args.format == "json":
        print(json.dumps({"ok": not failed, "files": list(args.files), "failed": failed,
                          "diagnostics": records}, indent=2))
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
    p.add_argument("--steps", type=STEPS, required=True, metavar="N")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--plot", nargs="?", const="", default=None, metavar="NEURONS",
                   help="also write traces.png; optionally a comma-separated list of neurons")


def cmd_simulate(args) -> int:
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
    from .simulate import simulate
    panels = _plot_panels(network, plot_names) if args.plot is not None else None
    written = simulate(network, inputs, args.steps, args.out, behaviour=behaviour, panels=panels)
    out = Path(args.out)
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
        _print_diagnostics(found, sys.stdout)  # findings are the command's output
        warnings = sum(1 for d in found if d.severity == "warning")
        print(f"{file}: {warnings} warning(s)")
    return 1 if failed else 0


def cmd_schema(args) -> int:
    if args.experiment:
        from .experiments.spec import experiment_schema
        print(json.dumps(experiment_schema(), indent=2))
        return 0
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
    return 1 if changes else 0  # as diff(1): 0 same, 1 different, 2 trouble


def add_run(p):
    p.add_argument("file", nargs="?", default=RUN.file, metavar="FILE",
                   help="network file, or a packaged network by name")
    p.add_argument("--duration", type=_number(0, 3600, open_low=True), default=RUN.duration_s,
                   metavar="SECONDS", help="closed-loop time")
    p.add_argument("--seed", type=_whole(0, 2**32 - 1), default=RUN.seed, metavar="K",
                   help="draws the start pose, CPG phase, frictions, ball mass, servo gains "
                   "and sensor noise (docs/running.md)")
    p.add_argument("--nominal", action="store_true", help="no perturbation: the model as "
                   "written (the seed then changes nothing)")
    p.add_argument("--no-switches", dest="switches", action="store_false",
                   help="ignore the network's switches: the start behaviour throughout")
    p.add_argument("--out", metavar="DIR", help="a fresh directory (by default "
                   "runs/<time>-<behaviour>-<scene>-seed<K>)")
    p.add_argument("--video", metavar="OUT.mp4", help="also render a video (offscreen)")
    p.add_argument("--viewer", action="store_true", help="watch in MuJoCo's viewer (needs a "
                   "display)")
    p.add_argument("--overlay", metavar="FILE", help="parameter overlay written by netspec tune")


class _Bar:
    """A tqdm progress bar with ETA on a terminal's stderr; nothing when not a tty."""

    def __init__(self, total: float, unit: str, desc: str):
        self.bar = None
        if sys.stderr.isatty():
            try:
                from tqdm import tqdm
            except ImportError:
                return
            self.bar = tqdm(total=total, unit=unit, desc=desc, leave=False, file=sys.stderr,
                            bar_format="{desc}: {percentage:3.0f}%|{bar}| {n:.1f}/{total:g} "
                                       "{unit} [{elapsed}<{remaining}]")

    def fraction(self, done: float) -> None:
        if self.bar is not None:
            self.bar.n = done * self.bar.total
            self.bar.refresh()

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def cmd_run(args) -> int:
    from .run import run, summary
    request = RunRequest(file=args.file, behaviour=args.behaviour, scene=args.scene,
                         slope_deg=args.slope_deg, duration_s=args.duration, seed=args.seed,
                         nominal=args.nominal, switches=args.switches, out=args.out,
                         video=args.video, viewer=args.viewer, params=dict(args.params),
                         overlay=args.overlay)
    bar = _Bar(request.duration_s, "s simulated", "run")
    try:
        outcome = run(request, progress=bar.fraction if bar.bar is not None else None)
    finally:
        bar.close()
    print(summary(outcome))
    return 0


TUNE = TuneRequest(network="", behaviour="", out="")


def add_tune(p):
    p.add_argument("file", metavar="FILE")
    p.add_argument("--behaviour", required=True, metavar="B", help="the behaviour to tune")
    p.add_argument("--duration", type=_number(0, 3600, open_low=True), default=TUNE.duration_s,
                   metavar="SECONDS", help="closed-loop time per trial")
    p.add_argument("--seeds", type=_seed_list, default=TUNE.seeds, metavar="K,K,...",
                   help="seeds scored per candidate")
    p.add_argument("--params", metavar="NAME,...", help="a subset of the tunable parameters")
    p.add_argument("--objective", default=None, metavar="OBJ",
                   help="distance, ball, an objective the network declares, or an expression "
                   "of run metrics (default: ball for ball scenes, distance otherwise)")
    p.add_argument("--aggregate", choices=("min", "mean"), default=TUNE.aggregate)
    p.add_argument("--generations", type=_whole(1, 100_000), default=TUNE.generations,
                   metavar="G", help="generations in all (--resume continues up to G)")
    p.add_argument("--popsize", type=_whole(2, 10_000), default=TUNE.popsize, metavar="P",
                   help="candidates per generation")
    p.add_argument("--sigma", type=_number(0, 1, open_low=True), default=TUNE.sigma,
                   help="initial step, in units of each parameter's range")
    p.add_argument("--also-slope-deg", type=_slope_list, default=(), metavar="D,D,...",
                   help="more ramp angles, each scored on every seed like --slope-deg")
    p.add_argument("--workers", type=_whole(1, 256), default=TUNE.workers, metavar="N",
                   help="worker processes")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--resume", action="store_true", help="continue the search saved in DIR "
                   "(up to --generations in all)")
    p.add_argument("--force", action="store_true", help="start over in a DIR an earlier "
                   "search used (its files are replaced)")


def cmd_tune(args) -> int:
    from .tune import tune
    seeds = args.seeds
    request = TuneRequest(
        network=str(args.file), behaviour=args.behaviour, out=args.out, scene=args.scene,
        slope_deg=args.slope_deg, also_slopes=args.also_slope_deg, duration_s=args.duration,
        seeds=seeds,
        params=tuple(n.strip() for n in args.params.split(",")) if args.params else None,
        objective=args.objective, aggregate=args.aggregate, generations=args.generations,
        popsize=args.popsize, sigma=args.sigma, workers=args.workers, resume=args.resume,
        force=args.force)
    bar = _Bar(request.generations * request.popsize, "candidates", "tune")
    try:
        result = tune(request, progress=(lambda done: bar.fraction(
            done / (request.generations * request.popsize))) if bar.bar is not None else None)
    finally:
        bar.close()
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


def add_experiment(p):
    p.add_argument("file", metavar="FILE", help="an experiment file (netspec-experiment: 1)")
    p.add_argument("--out", required=True, metavar="DIR", help="results (resumed if it holds "
                   "the same experiment's)")
    p.add_argument("--workers", type=_whole(1, 256), default=None, metavar="N",
                   help="worker processes (default: every core)")
    p.add_argument("--force", action="store_true", help="add to results of another "
                   "experiment or network version")
    p.add_argument("--scheduler", type=_scheduler, metavar="ADDRESS", help="run on a Dask "
                   "cluster: tcp://HOST:PORT (a running scheduler) or local:N (start N local "
                   "workers); needs dask[distributed]")


def _scheduler(text: str) -> str:
    import re
    if re.fullmatch(r"local:([1-9][0-9]{0,2})", text) or \
            re.fullmatch(r"(tcp|tls)://[A-Za-z0-9.\-\[\]:]+:[0-9]{1,5}", text):
        return text
    raise argparse.ArgumentTypeError(f"expected tcp://HOST:PORT or local:N, got {text!r}")


def cmd_experiment(args) -> int:
    from .artifacts import atomic_write, write_json
    from .experiments.runner import run_experiment
    from .experiments.spec import load_experiment
    from .experiments.summary import failed, markdown, md_escape, summarize
    experiment = load_experiment(args.file)
    if experiment.spec.expect:
        require("netspec experiment (its report's figure)", "matplotlib")
    bar = _Bar(len(experiment.trials), "trials", "experiment")
    try:
        records = run_experiment(experiment, args.out, args.workers, args.force,
                                 progress=(lambda done, total: bar.fraction(done / total))
                                 if bar.bar is not None else None, scheduler=args.scheduler)
    finally:
        bar.close()
    summary = summarize(experiment, records)
    out = Path(args.out)
    write_json(out / "summary.json", summary)
    figure = None
    from .views.plots import MAX_DRAWN_CELLS, MAX_DRAWN_METRICS, plot_experiment
    panels = len({c["metric"] for c in summary["expectations"]})
    if len(summary["cells"]) > MAX_DRAWN_CELLS or panels > MAX_DRAWN_METRICS:
        print(f"note: report.png not drawn ({len(summary['cells'])} cells, {panels} checked "
              f"metrics; it draws at most {MAX_DRAWN_CELLS} and {MAX_DRAWN_METRICS})",
              file=sys.stderr)
    elif panels and summary["cells"]:
        figure = plot_experiment(out / "report.png", summary).name
    atomic_write(out / "report.md", lambda fh: fh.write(
        f"# {md_escape(experiment.name)}\n\n" + markdown(summary, figure)))
    errors = sum(len(c["errors"]) for c in summary["cells"])
    print(f"{experiment.name}: {summary['trials']}/{summary['expected_trials']} trials in "
          f"{len(summary['cells'])} cells" + (f", {errors} failed to run" if errors else "")
          + f" -> {out}/summary.json, report.md" + (f", {figure}" if figure else ""))
    for cell in summary["cells"]:
        print(f"  {cell['label']}: success {cell['success'] * 100:.0f} % of {cell['n']}")
    bad = failed(summary)
    for label in bad:
        print(f"expectation failed: {label}", file=sys.stderr)
    return 1 if bad else 0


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
    ("lint", "warnings for valid but likely wrong networks", [], add_files, cmd_lint),
    ("schema", "print the JSON Schema of the network format (or of experiment files)", [],
     lambda p: p.add_argument("--experiment", action="store_true", help="the schema of "
                              "experiment files instead"), cmd_schema),
    ("diff", "semantic diff of two networks", [], add_diff, cmd_diff),
    ("run", "closed loop in MuJoCo: metrics, time series, plots, video",
     [BEHAVIOUR, SCENE, PARAM], add_run, cmd_run),
    ("tune", "CMA-ES over the network's tunable parameters; writes an overlay",
     [SCENE], add_tune, cmd_tune),
    ("examples", "copy the shipped networks, modules and robot models into DIR", [],
     add_examples, cmd_examples),
    ("experiment", "run a grid of trials (an experiment file) on a process pool, resumably; "
     "check its expectations", [], add_experiment, cmd_experiment),
    ("completion", "print a shell completion script (bash, zsh or tcsh)", [],
     lambda p: p.add_argument("shell", choices=("bash", "zsh", "tcsh")), None),
]


def build_parser() -> argparse.ArgumentParser:
    parser = _Parser(prog="netspec", description="Declarative neural controllers for robots: "
                     "check, draw and run networks of typed neurons (docs/format.md).",
                     epilog="Run 'netspec COMMAND --help' for a command's options and "
                     "examples. Exit codes: 0 ok, 1 a problem in a file or a run, 2 a usage "
                     "error.", formatter_class=_Help)
    parser.add_argument("--version", action="version", version=f"netspec {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    sub.required = True
    for name, help_text, parents, add, handler in COMMANDS:
        p = sub.add_parser(name, help=help_text, description=help_text, parents=parents,
                           formatter_class=_Help,
                           epilog="examples:\n" + "\n".join(
                               "  " + line for line in EXAMPLES[name].splitlines()))
        add(p)
        p.set_defaults(handler=handler or (lambda args, parser=parser:
                                           _completion(parser, args.shell)))
    return parser


def _completion(parser: argparse.ArgumentParser, shell: str) -> int:
    import shtab
    print(shtab.complete(parser, shell=shell))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    from . import neurons
    for problem in neurons.plugin_errors():  # a broken plugin is reported, never fatal
        print(f"netspec: warning: {problem}", file=sys.stderr)
    try:
        return args.handler(args)
    except NetspecError as exc:
        _print_diagnostics(exc.diagnostics, dropped=exc.dropped)
        usage = all(d.span is None and d.code in USAGE_CODES for d in exc.diagnostics)
        return 2 if usage else 1
    except BrokenPipeError:  # `netspec schema | head`: the reader left; say nothing
        import os
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 0
    except KeyboardInterrupt:
        print("interrupted", file=sys.stderr)
        return 130


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
