"""The ``qdframe plan`` command and the ``plan`` pipeline stage (both run runner.run_plan)."""

from __future__ import annotations

from pathlib import Path
import copy
from typing import Any, Optional, Union

from qdframe.cli.commands import add_overwrite
from qdframe.errors import UserError
from qdframe.storage.outputs import OutputFolder


class PlanCommand:
    name = "plan"
    help = "run a planning recipe (MCTS + A* model-predictive control with a robot and a repertoire)"

    def add_arguments(self, parser) -> None:
        parser.add_argument("plan", help="the plan YAML file")
        parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="KEY=VALUE",
                            help="override a plan value, e.g. --set mcts.iterations=500 or "
                                 "--set repertoire=runs/hexapod-quick/layer2")
        parser.add_argument("--out", help="output folder (required unless --check)")
        parser.add_argument("--check", action="store_true", help="validate the plan (and its arena, "
                            "repertoire and robot parameters) without running it")
        parser.add_argument("--quiet", action="store_true", help="no line per controller")
        add_overwrite(parser)

    def claims(self, raw: dict) -> bool:
        """A plan file or an arena file, not a recipe: no ``task``, and at least one key only
        plans have, or an arena's required keys."""
        return "task" not in raw and (bool(set(raw) & {"arena", "repertoire", "robot", "variants", "swing"})
                                      or _is_arena(raw))

    def check_file(self, path: str, overrides: list[str]) -> str:
        """Validate a plan (its arena, repertoire and robot parameters too) or an arena; the "ok" line."""
        from qdframe.recipes.recipe import read_yaml

        from qdframe_planning.maps.arena import load_arena
        from qdframe_planning.plan import load_plan
        from qdframe_planning.runner import make_robot

        if _is_arena(read_yaml(Path(path))):
            if overrides:
                raise UserError(f"{path}: an arena file takes no --set")
            arena = load_arena(path)
            cells = f"map {arena.map_cells[0]} x {arena.map_cells[1]} cells, " if arena.map_cells else ""
            return (f"{path}: ok (arena {arena.bounds[2] - arena.bounds[0]:g} x "
                    f"{arena.bounds[3] - arena.bounds[1]:g} m, {cells}{len(arena.walls)} wall(s), "
                    f"{len(arena.goals)} goal(s))")
        plan = load_plan(path, overrides)
        make_robot(plan).close()
        return (f"{path}: ok ({len(plan.variants)} variant(s), {len(plan.arena.goals)} arena goal(s), "
                f"robot {plan.robot['type']}, repertoire {plan.repertoire})")

    def run(self, args) -> int:
        from qdframe_planning.plan import load_plan
        from qdframe_planning.runner import run_plan

        if args.check:
            print(self.check_file(args.plan, args.overrides))
            return 0
        plan = load_plan(args.plan, args.overrides)
        if not args.out:
            raise UserError("qdframe plan: --out DIR is required (or --check to validate only)")
        out = Path(args.out)
        with OutputFolder(out, "plan", overwrite=args.overwrite, inputs=[plan.repertoire]):
            run_plan(plan, out, progress=not args.quiet)
        print(f"plan complete: {out} (summary: {out / 'summary.md'})")
        return 0


def _is_arena(raw: dict) -> bool:
    """An arena file: its required keys, and nothing a plan has."""
    return ({"start", "goals"} <= set(raw) and bool(set(raw) & {"size", "map"})
            and not set(raw) & {"arena", "repertoire", "robot"})


class PlanStage:
    """Pipeline stage: run the plan ``plan`` with overrides ``set``; the input ``repertoire`` (an earlier
    stage's run folder), when given, replaces the plan's. Given a foreach stage (several run
    folders), the plan runs once per repertoire into NAME/ (NAME the folder's name, e.g. seed0) and
    the stage's summary.json / summary.md pool them (outputs.pooled_summary): the plan's groups
    over repertoires and planner seeds, and between the repertoires (each once, by its runs' mean).

    The pipeline reuses a finished stage when its params, inputs and ``digest_files`` (the plan
    file, its arena file and that one's map file) are unchanged. base_dir: given by the pipeline
    (the pipeline file's folder); the working directory otherwise.

    Parameters:
        plan: a plan file, relative to the pipeline file's folder, or the plan itself as a
            mapping (its paths relative to that folder too), as ``qdframe plan`` reads
        set: KEY.PATH=VALUE overrides of the plan (values are YAML), as ``qdframe plan --set``
            (null: none)

    Inputs:
        repertoire: the layer-2 run the plan's robot walks with, replacing the plan's
            ``repertoire``; a ``foreach`` stage's runs: the plan once per run, pooled (optional:
            without it, the plan's own repertoire; any other name is refused)
    """

    context_params = ("base_dir",)

    def __init__(self, *, plan: Union[str, dict[str, Any]], set: Optional[list[str]] = None,
                 base_dir: Optional[Path] = None) -> None:
        self.base_dir = Path(base_dir) if base_dir is not None else Path.cwd()
        self.plan = plan if isinstance(plan, dict) else self.base_dir / plan
        self.overrides = list(set or [])

    def digest_files(self) -> list[Path]:
        """Files whose contents decide the result: the plan file (if any), its arena file and the
        arena's map file (if any)."""
        from qdframe_planning.maps.arena import map_file
        from qdframe_planning.plan import apply_overrides, read_plan_dict, resolve_arena_path

        if isinstance(self.plan, dict):
            data = apply_overrides(copy.deepcopy(self.plan), self.overrides, "plan stage: params.plan")
            files, base = [], self.base_dir
        else:
            data = read_plan_dict(self.plan, self.overrides)
            files, base = [Path(self.plan)], Path(self.plan).parent
        arena = data.get("arena")
        if not isinstance(arena, str) or not arena:
            return files  # no arena file named (not its folder: a folder has no contents to digest); the run says so
        files.append(resolve_arena_path(arena, base))
        extra = map_file(files[-1])
        return files + ([extra] if extra is not None and extra.exists() else [])  # a missing one: load_arena says so

    def run(self, inputs: dict, out: Path, progress: bool) -> None:
        import json

        from qdframe_planning.outputs import plain, pooled_markdown, pooled_summary
        from qdframe_planning.runner import run_plan

        unknown = sorted(name for name in inputs if name != "repertoire")
        if unknown:
            raise UserError(f"plan stage: unknown input {unknown[0]!r} (inputs: repertoire)")
        repertoire = inputs.get("repertoire")
        if not isinstance(repertoire, list):
            run_plan(self._load(repertoire), out, progress=progress)
            return
        names = [Path(folder).name for folder in repertoire]
        if len(set(names)) < len(names):
            raise UserError(f"plan stage: inputs.repertoire: two run folders share a name ({names}); "
                            "the runs are written to one folder per name")
        plans = [self._load(folder) for folder in repertoire]  # every one checked before any runs
        out = Path(out)
        summaries = {name: run_plan(plan, out / name, progress=progress) for name, plan in zip(names, plans)}
        pooled = pooled_summary(summaries)
        (out / "summary.json").write_text(json.dumps(plain(pooled), indent=1))
        (out / "summary.md").write_text(pooled_markdown(pooled))

    def _load(self, repertoire):
        """The plan with ``repertoire`` (a run folder, or None: the plan's own)."""
        from qdframe_planning.plan import apply_overrides, load_plan, plan_from_dict

        if isinstance(self.plan, dict):
            data = apply_overrides(copy.deepcopy(self.plan), self.overrides, "plan stage: params.plan")
            if repertoire is not None:
                data["repertoire"] = str(repertoire)
            return plan_from_dict(data, source="plan stage: params.plan", base_dir=self.base_dir)
        return load_plan(self.plan, self.overrides, repertoire=repertoire)
