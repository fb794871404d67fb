"""The built-in command-line commands. A plugin adds its own the same way: register, under
kind ``command``, an object with ``name``, ``help``, ``add_arguments(parser)`` and
``run(args) -> int`` (the exit code). A command whose files are not recipes (the planning
plugin's plan files) may also offer ``claims(raw: dict) -> bool`` and
``check_file(path, overrides) -> str`` (the "ok" line): ``qdframe validate`` then checks such
files with it."""

from __future__ import annotations

import argparse
import sys
from contextlib import contextmanager
from pathlib import Path

from qdframe.errors import Interrupted, RecipeError, UserError


class Command:
    name = ""
    help = ""

    def add_arguments(self, parser: argparse.ArgumentParser) -> None:
        pass

    def run(self, args: argparse.Namespace) -> int:
        raise NotImplementedError


def add_overwrite(parser: argparse.ArgumentParser) -> None:
    """The one flag every command that writes an output folder takes to replace an existing one."""
    parser.add_argument("--overwrite", action="store_true",
                        help="replace an existing output folder (only one qdframe made)")


def _add_set(parser):
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                        help="override a recipe value, e.g. --set container.shape=[50,50]; on a "
                             "pipeline, in every recipe stage (after its own set:)")


class Run(Command):
    name, help = "run", "run a recipe into a run folder"

    def add_arguments(self, parser):
        parser.add_argument("recipe", help="the recipe YAML file")
        _add_set(parser)
        parser.add_argument("--out", help="run folder (default: runs/<recipe name>)")
        add_overwrite(parser)
        parser.add_argument("--quiet", action="store_true", help="no progress bar")
        parser.add_argument("--until", metavar="STAGE",
                            help="on a pipeline, stop after this stage (run again without it to go on)")

    def run(self, args):
        from qdframe.runs.pipeline import is_pipeline, run_pipeline
        from qdframe.recipes.recipe import load_recipe, read_yaml
        from qdframe.runs.run import start_run

        if is_pipeline(read_yaml(Path(args.recipe))):
            out = Path(args.out) if args.out else Path("runs") / Path(args.recipe).stem
            try:
                run_pipeline(args.recipe, out, overrides=args.overrides, progress=not args.quiet,
                             overwrite=args.overwrite, until=args.until)
            except KeyboardInterrupt:
                raise Interrupted("the same command continues it: finished stages are reused and "
                                  "an interrupted run resumes") from None
            print(f"pipeline complete: {out}" if args.until is None else
                  f"pipeline complete up to stage {args.until}: {out}")
            return 0
        if args.until is not None:
            raise UserError(f"{args.recipe}: --until names a pipeline's stage; this is a single recipe")
        recipe = load_recipe(args.recipe, args.overrides)
        out = Path(args.out) if args.out else Path("runs") / recipe["name"]
        with _in_file(args.recipe):  # a component refusing its parameters names the file too
            try:
                run = start_run(recipe, out, overwrite=args.overwrite, progress=not args.quiet)
            except KeyboardInterrupt:
                raise Interrupted(after_interrupt(out)) from None
        print(f"run complete: {run.path}")
        return 0


def after_interrupt(out: Path) -> str:
    """What is left of a run into ``out`` that a Ctrl-C stopped, and how to go on."""
    from qdframe.storage.results import RunDir

    try:
        status = RunDir(out).read_status().get("status")
    except UserError:  # no run.json (nothing was kept), or an unreadable one
        status = None
    if status == "interrupted":
        return f"`qdframe resume {out}` continues it from its newest checkpoint"
    return (f"the run stopped before its first generation was recorded, so it kept nothing and {out} "
            f"is as it was before; run the same command again")


class Resume(Command):
    name, help = ("resume", "continue an interrupted run from its newest checkpoint, or extend a "
                  "complete one whose budget was raised in its recipe.yaml")

    def add_arguments(self, parser):
        parser.add_argument("run_dir")
        parser.add_argument("--quiet", action="store_true", help="no progress bar")

    def run(self, args):
        from qdframe.runs.run import resume_run

        said = []

        def extending(text):  # said at once: a long extension should not look like a resume
            said.append(text)
            print(f"{args.run_dir}: {text.replace('extended', 'extending', 1)} (its budget was raised)",
                  file=sys.stderr, flush=True)

        try:
            run = resume_run(args.run_dir, progress=not args.quiet, on_extend=extending)
        except KeyboardInterrupt:
            raise Interrupted(after_interrupt(Path(args.run_dir))) from None
        print(f"run complete: {run.path}" + (f" ({said[0]})" if said else ""))
        return 0


class Validate(Command):
    name, help = "validate", "check a recipe without running it"

    def add_arguments(self, parser):
        parser.add_argument("recipe")
        _add_set(parser)

    def run(self, args):
        from qdframe.recipes.build import build
        from qdframe.runs.pipeline import is_pipeline, validate_pipeline
        from qdframe.recipes.recipe import load_recipe, read_yaml
        from qdframe.recipes.schema import is_placeholder

        raw = read_yaml(Path(args.recipe))
        if is_pipeline(raw):
            for line in validate_pipeline(args.recipe, args.overrides):
                print(line)
            print(f"{args.recipe}: ok")
            return 0
        owner = _claiming_command(raw)
        if owner is not None:
            print(owner.check_file(args.recipe, args.overrides))
            return 0
        recipe = load_recipe(args.recipe, args.overrides, check_inputs=False)
        with _in_file(args.recipe):
            build(recipe)
        missing = sorted({v[8:-1] for v in _strings(recipe["task"]) if is_placeholder(v)})
        note = f" (inputs to give when run: {', '.join(missing)})" if missing else ""
        print(f"{args.recipe}: ok{note}")
        return 0


def _claiming_command(raw: dict):
    """The registered command that claims a non-recipe file (``claims(raw)``), or None."""
    from qdframe.plugins import load_registry

    registry = load_registry()
    for name in registry.names("command"):
        command = registry.get("command", name)
        if hasattr(command, "claims") and command.claims(raw):
            return command
    return None


@contextmanager
def _in_file(path: str):
    """Prefix RecipeErrors raised while building a recipe's components with its file."""
    try:
        yield
    except RecipeError as exc:
        raise RecipeError(f"{path}: {exc}") from None


def _strings(value):
    if isinstance(value, dict):
        for v in value.values():
            yield from _strings(v)
    elif isinstance(value, list):
        for v in value:
            yield from _strings(v)
    elif isinstance(value, str):
        yield value


class Plugins(Command):
    name, help = "plugins", "list registered components and the plugin each comes from"

    def run(self, args):
        from qdframe.plugins import load_registry

        registry = load_registry()
        entries = registry.entries()
        width = max(len(e.name) for e in entries)
        kind = None
        for e in entries:
            if e.kind != kind:
                kind = e.kind
                print(f"{kind}s:")
            print(f"  {e.name:<{width}}  {e.source}")
        if registry.broken:
            print("broken plugins (skipped):")
            for b in registry.broken:
                print(f"  {b.name:<{width}}  {b.distribution}: {b.error}")
        return 0


class Status(Command):
    name, help = "status", "where a run or a pipeline's runs stand (done / budget, pace, time left)"

    def add_arguments(self, parser):
        parser.add_argument("path", help="a run folder, or a pipeline's output folder")

    def run(self, args):
        from qdframe.runs.status import status_lines

        for line in status_lines(args.path):
            print(line)
        return 0


class Report(Command):
    name, help = "report", "write PNG figures of a run (archive heat map or projections, metric curves)"

    def add_arguments(self, parser):
        parser.add_argument("run_dir")
        parser.add_argument("--out", help="figure folder (default: RUN_DIR/report)")
        add_overwrite(parser)

    def run(self, args):
        from qdframe.storage.outputs import OutputFolder
        from qdframe.analysis.report import report
        from qdframe.storage.results import check_complete

        check_complete(Path(args.run_dir), "report")
        out = Path(args.out) if args.out else Path(args.run_dir) / "report"
        with OutputFolder(out, "report", overwrite=args.overwrite, inputs=[args.run_dir]):
            for path in report(args.run_dir, out):
                print(path)
        return 0


class Compare(Command):
    name, help = "compare", "compare runs, or groups of runs (seeds): a table and metric curves"

    def add_arguments(self, parser):
        parser.add_argument("runs", nargs="+", metavar="RUN_OR_GROUP",
                            help="a run folder, a folder of run folders (a foreach stage: one group), "
                                 "or LABEL=DIR,DIR,... (a group of those runs, or of the runs in those folders)")
        parser.add_argument("--out", default="comparison", help="output folder (default: comparison)")
        parser.add_argument("--stat", choices=["median", "mean"], default="median",
                            help="group curves: median and inter-quartile band (default), or mean "
                                 "and 95 %% interval")
        parser.add_argument("--generation", type=int, metavar="G",
                            help="read every run at generation G rather than at its end (runs of "
                                 "different budgets, compared where the shorter end)")
        parser.add_argument("--allow-mismatch", action="store_true",
                            help="compare groups anyway whose runs differ in task, container or budget "
                                 "(or groups that differ in container or budget), with a warning line "
                                 "saying what differs; a run given twice is always refused")
        add_overwrite(parser)

    def run(self, args):
        from qdframe.analysis.groups import check_groups, check_runs_once, compare_groups, parse_groups
        from qdframe.storage.outputs import OutputFolder
        from qdframe.analysis.report import compare
        from qdframe.storage.results import check_complete

        groups = parse_groups(args.runs)
        folders = [f for group in groups.values() for f in group]
        for folder in folders:
            check_complete(folder, "compare")
        per_run = all(len(group) == 1 for group in groups.values()) and args.generation is None
        if per_run:  # a table of runs side by side (of any settings), not of groups
            check_runs_once(groups)
        else:  # before the output folder is claimed
            check_groups(groups, args.generation, args.allow_mismatch)
        with OutputFolder(args.out, "compare", overwrite=args.overwrite, inputs=folders):
            if per_run:
                table, figures = compare(folders, args.out)
            else:
                table, figures = compare_groups(groups, args.out, args.stat, args.generation,
                                                args.allow_mismatch)
        print(table)
        for path in figures:
            print(path)
        return 0


class Reference(Command):
    name, help = "reference", "print the recipe reference (Markdown) from the live schema"

    def add_arguments(self, parser):
        parser.add_argument("--out", help="write to this file instead of standard output")

    def run(self, args):
        from qdframe.cli.reference import recipe_reference

        text = recipe_reference()
        if args.out:
            Path(args.out).write_text(text)
        else:
            print(text, end="")
        return 0


BUILTIN = [Run(), Resume(), Validate(), Status(), Plugins(), Report(), Compare(), Reference()]
