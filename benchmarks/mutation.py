"""Mutation score of the core's concept modules and the plugins' algorithms (mutmut).

    .venv/bin/python benchmarks/mutation.py                 # every module (long: hours)
    .venv/bin/python benchmarks/mutation.py scores grid     # some modules, by the names below
    .venv/bin/python benchmarks/mutation.py --list          # the modules and their test files
    .venv/bin/python benchmarks/mutation.py groups --record # measure, and write the scores table
    .venv/bin/python benchmarks/mutation.py --check         # measure, and fail on a fall (below)

Each module is mutated alone in a scratch copy of the repository (``--work``, a temporary folder
by default), and each mutant is run against that module's fast targeted test files only (below),
never the whole suite; mutmut further runs only the tests that call the mutated function. A
core module's copy still imports the plugins from where they are installed (this checkout), so
a change to what the plugins import while a run goes makes their tests fail and counts the
mutants they run as killed: leave the tree alone until the run ends, or work in another. Needs
the mutation extra (``pip install -e ".[mutation]"``). Prints killed / total and the score per
module, then every surviving mutant (file:line and the change). Mutants listed in
``benchmarks/mutation_equivalent/*.yaml`` (keyed by file, function and change, with the reason
they cannot change behaviour) are left out of the score and shown apart. Not part of CI.

Kept that way: ``benchmarks/mutation_scores.json`` holds each module's last recorded score
(``--record`` writes the modules just measured). ``--check`` measures the modules given (all by
default) and exits 1 if any falls below 90 % or below its recorded score by more than one mutant,
if a measured module has no recorded score, or if a module of the core or the plugins is neither
in MODULES nor in LEFT_OUT (a new module shows up, with the reason to leave it out or its tests).
"""

from __future__ import annotations

import argparse
import ast
import importlib.util
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
from pathlib import Path

import yaml

REPO = Path(__file__).resolve().parents[1]
EQUIVALENT = Path(__file__).with_name("mutation_equivalent")  # one YAML file per area
SCORES = Path(__file__).with_name("mutation_scores.json")
FLOOR = 0.90  # every module's score, at least
PLANNING, HEXAPOD = "plugins/planning", "plugins/hexapod"


def props(*names: str) -> list[str]:
    """Some tests of tests/test_properties.py (its others would only slow the module's run)."""
    return [f"tests/test_properties.py::test_{n}" for n in names]


GRID_PROPS = props("grid_cells_follow_the_documented_rule",
                   "every_cell_centre_maps_to_its_own_cell_and_bounds_to_the_edges", "grid_insertion_is_sequential")
# the cell containers' CMA-MAE thresholds, improvement values and batch statuses, against a one-by-one oracle
THRESHOLD_TESTS = [f"tests/test_emitters.py::test_{n}" for n in (
    "threshold_update_is_the_one_by_one_rule", "plain_grid_value_is_improvement_over_the_cell_before_the_batch",
    "thresholds_checkpoint_and_cvt_has_them_too", "threshold_options_are_validated")]
CONTAINER_TESTS = ["tests/test_containers.py"] + THRESHOLD_TESTS + GRID_PROPS + props(
    "cvt_cells_are_the_nearest_centroids", "cvt_insertion_is_sequential_into_the_nearest_centroid",
    "archive_insertion_is_the_documented_sequence", "population_replacement_against_its_definition")
VARIATION_PROPS = props("polynomial_mutation_matches_debs_distribution", "polynomial_offspring_stay_in_bounds",
                        "offspring_stay_in_bounds_without_piling_up_on_them", "clip_piles_offspring_up_on_the_bound",
                        "reflected_gaussian_matches_the_folded_normal", "bounded_sbx_spread_is_cut_at_the_bound",
                        "sbx_spread_factor_follows_its_eta")

# the loop with emitters, budgets, seeds and resumes, run in-process
LOOP_TESTS = [f"tests/test_emitters.py::test_{n}" for n in (
    "interrupted_and_resumed_equals_uninterrupted", "per_emitter_metrics_add_up", "shipped_emitter_recipes_run",
    "selection_emitter_entry_is_todays_selector_and_variation", "bad_emitter_recipes_get_one_clear_error")] + [
    f"tests/test_run.py::test_{n}" for n in (
        "evaluation_budget_is_exact", "same_seed_same_result_different_seed_different",
        "init_from_starts_from_an_earlier_runs_members", "a_budget_of_no_generations_runs_the_initial_batch_and_says_so")]

# name -> (source file, package root it is imported from, targeted test files)
MODULES: dict[str, tuple[str, str, list[str]]] = {
    "grid": ("qdframe/containers/grid.py", ".", CONTAINER_TESTS),
    "cvt": ("qdframe/containers/cvt.py", ".", CONTAINER_TESTS),
    "archive": ("qdframe/containers/archive.py", ".", CONTAINER_TESTS + ["tests/test_scores.py", "tests/test_archive_oracles2.py"]),
    "cells": ("qdframe/containers/cells.py", ".", CONTAINER_TESTS),
    "base": ("qdframe/containers/base.py", ".", CONTAINER_TESTS),
    "population": ("qdframe/containers/population.py", ".", CONTAINER_TESTS + ["tests/test_population_oracles2.py"]),
    "scores": ("qdframe/operators/scores.py", ".", ["tests/test_scores.py"]),
    "selectors": ("qdframe/operators/selectors.py", ".", ["tests/test_selectors.py"]),
    "variation": ("qdframe/operators/variation.py", ".", ["tests/test_variation.py", "tests/test_variation_oracles2.py"] + VARIATION_PROPS),
    "algorithm": ("qdframe/algorithm.py", ".", ["tests/test_algorithm.py", "tests/test_algorithm_oracles2.py"] + LOOP_TESTS
                  + props("a_loop_restored_into_a_fresh_object_asks_the_same")),
    "checkpoint": ("qdframe/storage/checkpoint.py", ".", ["tests/test_checkpoint.py", "tests/test_checkpoint_oracles2.py"]),
    "recipe": ("qdframe/recipes/recipe.py", ".", ["tests/test_recipe.py", "tests/test_recipe_oracles2.py"]),
    "schema": ("qdframe/recipes/schema.py", ".", ["tests/test_recipe.py", "tests/test_schema_oracles2.py"]),
    "astar": (f"{PLANNING}/qdframe_planning/search/astar.py", PLANNING, [f"{PLANNING}/tests/test_astar.py", f"{PLANNING}/tests/test_astar_oracles2.py"]),
    "mcts": (f"{PLANNING}/qdframe_planning/search/mcts.py", PLANNING, [f"{PLANNING}/tests/test_mcts.py", f"{PLANNING}/tests/test_mcts_oracles2.py"]),
    "bo": (f"{PLANNING}/qdframe_planning/adapt/bo.py", PLANNING, [f"{PLANNING}/tests/test_bo.py"]),
    "fitness": (f"{HEXAPOD}/qdframe_hexapod/fitness.py", HEXAPOD,
                [f"{HEXAPOD}/tests/test_fitness.py", f"{HEXAPOD}/tests/test_ablations.py::test_the_three_readings_against_the_tangent"]
                + props("arrival_orientation_fitness_is_the_arc_tangent_error")),
    "gait": (f"{HEXAPOD}/qdframe_hexapod/gait.py", HEXAPOD, [f"{HEXAPOD}/tests/test_gait.py"]),
    "primitives": (f"{HEXAPOD}/qdframe_hexapod/primitives.py", HEXAPOD, [f"{HEXAPOD}/tests/test_primitives.py", f"{HEXAPOD}/tests/test_primitives_oracles2.py"]),
    # -- emitters and schedulers --------------------------------------------------------------
    "selection": ("qdframe/emitters/selection.py", ".", ["tests/test_emitters.py", "tests/test_selectors.py", "tests/test_emitter_oracles.py"]),
    "cma": ("qdframe/emitters/cma.py", ".", ["tests/test_emitters.py", "tests/test_emitter_oracles.py", "tests/test_cma_oracles.py"]),
    "cmaes": ("qdframe/emitters/cmaes.py", ".", ["tests/test_emitters.py", "tests/test_emitter_oracles.py", "tests/test_cma_oracles.py"]),
    "schedulers": ("qdframe/schedulers/base.py", ".", ["tests/test_emitters.py", "tests/test_emitter_oracles.py"]),
    "fixed": ("qdframe/schedulers/fixed.py", ".", ["tests/test_emitters.py", "tests/test_emitter_oracles.py"]),
    "bandit": ("qdframe/schedulers/bandit.py", ".", ["tests/test_emitters.py", "tests/test_emitter_oracles.py"]),
    # -- statistics and reports ---------------------------------------------------------------
    # groups: its oracle files only, on run folders written in the test; tests/test_groups.py and
    # test_compare_stage.py run recipes in their fixtures (25 s a mutant: hours), so the score is
    # a lower bound of the suite's
    "groups": ("qdframe/analysis/groups.py", ".", ["tests/test_statistics_oracles.py", "tests/test_stages_oracles.py", "tests/test_groups_oracles.py"]),
    "report": ("qdframe/analysis/report.py", ".", ["tests/test_report.py", "tests/test_statistics_oracles.py"]),
    "metrics": ("qdframe/runs/metrics.py", ".", ["tests/test_metrics.py", "tests/test_statistics_oracles.py", "tests/test_metrics_oracles.py"]),
    # -- run machinery ------------------------------------------------------------------------
    "outputs": ("qdframe/storage/outputs.py", ".", ["tests/test_outputs.py", "tests/test_lock.py", "tests/test_run_machinery_cases.py", "tests/test_outputs_oracles.py"]),
    "lock": ("qdframe/storage/lock.py", ".", ["tests/test_lock.py", "tests/test_run_machinery_cases.py", "tests/test_lock_oracles.py"]),
    "names": ("qdframe/storage/names.py", ".", ["tests/test_names.py", "tests/test_run_machinery_cases.py"]),
    "pipeline": ("qdframe/runs/pipeline.py", ".", ["tests/test_pipeline.py", "tests/test_names.py", "tests/test_run_machinery_cases.py",
                                              "tests/test_pipeline_oracles.py", "tests/test_pipeline_oracles2.py", f"{PLANNING}/tests/test_plan_stage_validation.py",
                                              "tests/test_run_extension.py::test_a_pipeline_extends_a_stage_whose_budget_grew_and_reruns_any_other_change"]),
    "stages": ("qdframe/analysis/compare.py", ".", ["tests/test_compare_stage.py", "tests/test_run_machinery_cases.py", "tests/test_stages_oracles.py"]),
    "run": ("qdframe/runs/run.py", ".", ["tests/test_run.py", "tests/test_interrupts.py", "tests/test_run_machinery_cases.py"] + LOOP_TESTS[-4:]),
    "status": ("qdframe/runs/status.py", ".", ["tests/test_cli.py", "tests/test_outputs.py", "tests/test_run_machinery_cases.py",
                                          "tests/test_status_oracles.py"]),
    "results": ("qdframe/storage/results.py", ".", ["tests/test_run.py", "tests/test_report.py", "tests/test_run_machinery_cases.py", "tests/test_results_oracles.py"]),
    "interrupts": ("qdframe/runs/interrupts.py", ".", ["tests/test_interrupts.py", "tests/test_run_machinery_cases.py"]),
    "cache": ("qdframe/executors/cache.py", ".", ["tests/test_cache.py"]),
    "yamlfile": ("qdframe/yamlfile.py", ".", ["tests/test_bad_inputs.py::test_numbers_with_an_exponent_and_no_dot_are_numbers", "tests/test_core_oracles.py"]),
    # -- executors ----------------------------------------------------------------------------
    # executor_base, serial, process: in-process and small-pool oracle tests only (test_executors.py and the
    # pool and Dask tests of test_executor_oracles.py start pools and sleep: 66 min for serial alone),
    # so their scores are lower bounds of the suite's
    "executor_base": ("qdframe/executors/base.py", ".", IN_PROCESS_EXECUTOR_TESTS := [f"tests/test_executor_oracles.py::test_{n}" for n in (
        "a_clean_batch_is_the_formula_in_genome_order_and_counted", "chunks_split_as_documented",
        "an_empty_batch_calls_no_task_and_counts_nothing", "a_job_that_always_raises_is_split_then_its_culprit_tried_1_plus_retries_times",
        "an_individual_that_fails_twice_needs_two_retries", "non_finite_results_charge_their_individual_only",
        "a_malformed_result_is_an_error_with_its_reason", "failed_individuals_get_placeholder_extras_of_the_right_kind",
        "all_failed_batch_is_all_nan", "options_and_inputs_are_checked_with_exact_messages",
        "start_fails_on_a_bad_task_name_before_any_worker", "a_failure_is_a_frozen_record",
        "serial_setup_and_close_run_once_in_this_process", "serial_timeout_is_per_individual_and_recorded_as_a_timeout",
        "serial_timeout_needs_the_main_thread")] + ["tests/test_executor_base_oracles.py"]),
    "serial": ("qdframe/executors/serial.py", ".", IN_PROCESS_EXECUTOR_TESTS + ["tests/test_serial_oracles.py"]),
    # process: its oracle file's tests with stand-in workers, the worker loop run in-process and three that
    # start workers of their own (the shared real pool's tests spawn replacements: 50 s a mutant under load)
    "process": ("qdframe/executors/process.py", ".", [f"tests/test_process_oracles.py::test_{n}" for n in (
        "close_ends_every_worker_cleanly_and_closes_its_task", "a_setup_that_ends_its_process_fails_start_with_the_exit_code",
        "a_worker_objects_pipe_ends_with_its_process", "worker_loop_sets_up_says_ready_answers_each_job_and_closes",
        "worker_loop_sends_an_error_for_a_result_that_cannot_be_pickled", "worker_loop_ends_at_end_of_file_and_still_closes_its_task",
        "worker_loop_reports_a_failed_setup_and_builds_nothing_more", "wait_is_given_every_pipe_and_process_and_the_nearest_deadline",
        "a_deadline_reached_kills_that_worker_only_and_fails_its_job_as_a_timeout", "each_message_is_handled_by_its_own_worker_in_one_wait",
        "a_setup_error_in_a_replacement_is_raised", "a_pipe_that_closes_mid_job_is_a_death_of_that_job",
        "a_worker_that_died_without_a_job_is_counted_and_replaced", "a_death_seen_by_the_sentinel_fails_the_job_it_had",
        "a_replacement_that_dies_before_it_is_ready_ends_the_batch", "send_gives_the_job_its_genomes_seeds_and_deadline",
        "run_gives_jobs_only_to_idle_ready_live_workers_until_all_are_settled",
        "close_asks_each_worker_to_stop_and_kills_it_after_a_five_second_grace", "options_defaults_and_pids",
        "a_worker_whose_pipe_closed_but_which_lingers_is_killed_as_dead", "one_worker_when_the_number_of_cores_is_unknown",
        "start_makes_the_workers_in_the_chosen_context_and_replacements_the_same")]
                + ["tests/test_executor_oracles.py::test_process_options_are_checked_with_exact_messages"]),
    # dask: its stand-in client and clock tests and the worker- and scheduler-side functions run in-process
    # (a LocalCluster a mutant, tests/test_executors.py's, takes 10-20 s to start under load)
    "dask": ("qdframe/executors/dask.py", ".", ["tests/test_dask_oracles.py"] + [f"tests/test_executor_oracles.py::test_dask_{n}" for n in (
        "documented_defaults_and_bounds", "worker_keeps_one_task_per_token", "teardown_waits_a_second_for_a_setup_then_closes_anyway",
        "scheduler_side_lookups", "nanny_kills_its_worker_process_outright")]),
    # -- the hexapod plugin ---------------------------------------------------------------------
    "world": (f"{HEXAPOD}/qdframe_hexapod/world.py", HEXAPOD, [f"{HEXAPOD}/tests/test_world.py", f"{HEXAPOD}/tests/test_damage.py", f"{HEXAPOD}/tests/test_physics_oracles.py", f"{HEXAPOD}/tests/test_world_oracles.py"]),
    "simulator": (f"{HEXAPOD}/qdframe_hexapod/engines/contract.py", HEXAPOD, [f"{HEXAPOD}/tests/test_simulator.py", f"{HEXAPOD}/tests/test_physics_oracles.py", f"{HEXAPOD}/tests/test_simulator_oracles.py"]),
    "engines": (f"{HEXAPOD}/qdframe_hexapod/engines/__init__.py", HEXAPOD, [f"{HEXAPOD}/tests/test_simulator.py", f"{HEXAPOD}/tests/test_physics_oracles.py", f"{HEXAPOD}/tests/test_simulator_oracles.py"]),
    "pybullet_sim": (f"{HEXAPOD}/qdframe_hexapod/engines/pybullet_engine.py", HEXAPOD, [f"{HEXAPOD}/tests/test_simulator.py", f"{HEXAPOD}/tests/test_physics_oracles.py", f"{HEXAPOD}/tests/test_mujoco_oracles.py", f"{HEXAPOD}/tests/test_pybullet_oracles.py"]),
    "mujoco_sim": (f"{HEXAPOD}/qdframe_hexapod/engines/mujoco_engine.py", HEXAPOD, [f"{HEXAPOD}/tests/test_simulator.py", f"{HEXAPOD}/tests/test_physics_oracles.py", f"{HEXAPOD}/tests/test_mujoco_oracles.py"]),
    "tasks": (f"{HEXAPOD}/qdframe_hexapod/tasks.py", HEXAPOD, [f"{HEXAPOD}/tests/test_tasks.py", f"{HEXAPOD}/tests/test_task_refusals.py", f"{HEXAPOD}/tests/test_physics_oracles.py", f"{HEXAPOD}/tests/test_tasks_oracles.py"]),
    "baseline": (f"{HEXAPOD}/qdframe_hexapod/baseline.py", HEXAPOD, [f"{HEXAPOD}/tests/test_tasks.py", f"{HEXAPOD}/tests/test_task_refusals.py", f"{HEXAPOD}/tests/test_gait.py", f"{HEXAPOD}/tests/test_physics_oracles.py"]),
    "thesis": (f"{HEXAPOD}/qdframe_hexapod/study/thesis.py", HEXAPOD, [f"{HEXAPOD}/tests/test_verdicts.py", f"{HEXAPOD}/tests/test_dllm_report_groups.py"]),
    "verdicts": (f"{HEXAPOD}/qdframe_hexapod/study/verdicts.py", HEXAPOD, [f"{HEXAPOD}/tests/test_verdicts.py", f"{HEXAPOD}/tests/test_verdicts_oracles.py"]),
    "dllm_report": (f"{HEXAPOD}/qdframe_hexapod/study/report.py", HEXAPOD, [f"{HEXAPOD}/tests/test_dllm_report_groups.py"]),
    # -- the planning plugin ------------------------------------------------------------------
    "mboa": (f"{PLANNING}/qdframe_planning/adapt/mboa.py", PLANNING, [f"{PLANNING}/tests/test_damage_recovery.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_mboa_defaults.py"]),
    "rte": (f"{PLANNING}/qdframe_planning/search/rte.py", PLANNING, [f"{PLANNING}/tests/test_damage_recovery.py", f"{PLANNING}/tests/test_planning_oracles.py"]),
    "guide": (f"{PLANNING}/qdframe_planning/search/guide.py", PLANNING, [f"{PLANNING}/tests/test_mcts.py", f"{PLANNING}/tests/test_mpc.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_guide_window.py"]),
    "mpc": (f"{PLANNING}/qdframe_planning/mpc.py", PLANNING, [f"{PLANNING}/tests/test_mpc.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_mpc_oracles.py"]),
    "runner": (f"{PLANNING}/qdframe_planning/runner.py", PLANNING, [f"{PLANNING}/tests/test_plan_file.py", f"{PLANNING}/tests/test_planning_oracles.py"]),
    "arena": (f"{PLANNING}/qdframe_planning/maps/arena.py", PLANNING, [f"{PLANNING}/tests/test_arena.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_arena_oracles.py"]),
    "gridmap": (f"{PLANNING}/qdframe_planning/maps/gridmap.py", PLANNING, [f"{PLANNING}/tests/test_gridmap.py", f"{PLANNING}/tests/test_planning_oracles.py"]),
    "adaptations": (f"{PLANNING}/qdframe_planning/adapt/adaptations.py", PLANNING, [f"{PLANNING}/tests/test_bo.py", f"{PLANNING}/tests/test_plugin_components.py", f"{PLANNING}/tests/test_planning_oracles.py"]),
    "plan": (f"{PLANNING}/qdframe_planning/plan.py", PLANNING, [f"{PLANNING}/tests/test_plan_file.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_plan_oracles.py"]),
    "geometry": (f"{PLANNING}/qdframe_planning/maps/geometry.py", PLANNING, [f"{PLANNING}/tests/test_arena.py", f"{PLANNING}/tests/test_planning_oracles.py"]),
    "occupancy": (f"{PLANNING}/qdframe_planning/maps/grid.py", PLANNING, [f"{PLANNING}/tests/test_astar.py", f"{PLANNING}/tests/test_arena.py", f"{PLANNING}/tests/test_planning_oracles.py"]),
    "plan_outputs": (f"{PLANNING}/qdframe_planning/outputs.py", PLANNING, [f"{PLANNING}/tests/test_plan_summaries.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_plan_outputs_oracles.py"]),
    "repertoire": (f"{PLANNING}/qdframe_planning/repertoire.py", PLANNING, [f"{PLANNING}/tests/test_plan_file.py", f"{PLANNING}/tests/test_planning_oracles.py"]),
    "synthetic": (f"{PLANNING}/qdframe_planning/synthetic.py", PLANNING, [f"{PLANNING}/tests/test_mpc.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_synthetic_oracles.py"]),
    "plan_stage": (f"{PLANNING}/qdframe_planning/commands.py", PLANNING, [f"{PLANNING}/tests/test_plan_summaries.py", f"{PLANNING}/tests/test_plan_hexapod.py", f"{PLANNING}/tests/test_planning_oracles.py", f"{PLANNING}/tests/test_plan_stage_oracles.py"]),
    # -- the rest of the core and the plugins -----------------------------------------------------
    "build": ("qdframe/recipes/build.py", ".", ["tests/test_recipe.py", "tests/test_algorithm.py", "tests/test_core_oracles.py",
                                        "tests/test_build_oracles.py"]),
    "registry": ("qdframe/plugins.py", ".", ["tests/test_plugins.py", "tests/test_core_oracles.py", "tests/test_registry_oracles.py"]),
    # task: without tests/test_executors.py, whose pools and sleeps make each mutant a minute or
    # two (every executor test calls Task.evaluate); the score is a lower bound of the suite's
    "task": ("qdframe/task.py", ".", ["tests/test_algorithm.py", "tests/test_core_oracles.py",
                                      "tests/test_executor_base_oracles.py", "tests/test_serial_oracles.py",
                                      "tests/test_evaluation_oracles.py"]),
    "core_robot": ("qdframe/robot.py", ".", [f"{PLANNING}/tests/test_plugin_components.py", "tests/test_core_oracles.py"]),
    "neighbours": ("qdframe/neighbours.py", ".", ["tests/test_scores.py", "tests/test_containers.py", "tests/test_core_oracles.py"]),
    "functions": ("qdframe/tasks/functions.py", ".", ["tests/test_reference.py", "tests/test_algorithm.py", "tests/test_core_oracles.py", "tests/test_functions_oracles.py"]),
    # arm: not tests/test_tutorials.py, which runs whole tutorials (minutes a mutant) and reads the
    # plugin packages the scratch copy leaves out; the score is a lower bound of the suite's
    "arm": ("qdframe/tasks/arm.py", ".", ["tests/test_algorithm.py", "tests/test_core_oracles.py", "tests/test_arm_oracles.py"]),
    "hexapod_robot": (f"{HEXAPOD}/qdframe_hexapod/robot.py", HEXAPOD, [f"{HEXAPOD}/tests/test_simulator.py", f"{HEXAPOD}/tests/test_damage.py", f"{HEXAPOD}/tests/test_physics_oracles.py", f"{HEXAPOD}/tests/test_robot_oracles.py"]),
    "layer1_study": (f"{HEXAPOD}/qdframe_hexapod/study/layer1.py", HEXAPOD, [f"{HEXAPOD}/tests/test_layer1_study.py", f"{HEXAPOD}/tests/test_physics_oracles.py"]),
    "versatility": (f"{HEXAPOD}/qdframe_hexapod/study/versatility.py", HEXAPOD, [f"{HEXAPOD}/tests/test_layer1_study.py", f"{HEXAPOD}/tests/test_physics_oracles.py"]),
    "quadruped_tasks": ("plugins/quadruped/qdframe_quadruped/tasks.py", "plugins/quadruped", ["plugins/quadruped/tests/test_quadruped.py", f"{HEXAPOD}/tests/test_physics_oracles.py"]),
}
# Modules left out, each with its reason: printing and plain data, or no logic of their own.
LEFT_OUT = {
    "qdframe/cli/main.py": "argument parsing and printing of one line per error; its exits are checked end to end",
    "qdframe/cli/commands.py": "argparse wiring of the commands to the modules above",
    "qdframe/cli/reference.py": "prints the schema as Markdown; tests/test_docs.py compares it with docs/recipes.md",
    "qdframe/errors.py": "exception classes only",
    "qdframe/individuals.py": "a plain data class of arrays",
    "qdframe/builtin.py": "the registration list of the built-in components (tests/test_plugins.py lists them)",
    "qdframe/emitters/base.py": "the emitter interface: methods that raise NotImplementedError",
    "plugins/hexapod/qdframe_hexapod/plugin.py": "the plugin's registration list",
    "plugins/planning/qdframe_planning/plugin.py": "the plugin's registration list",
    "plugins/quadruped/qdframe_quadruped/plugin.py": "the plugin's registration list",
    "plugins/quadruped/qdframe_quadruped/robot.py": "the quadruped's LeggedSpec: numbers, no logic",
    "plugins/hexapod/qdframe_hexapod/replay.py": "opens a GUI window or renders frames; its refusals run in test_end_to_end.py",
    "plugins/planning/qdframe_planning/plot.py": "matplotlib drawing; test_plot.py checks what is drawn, not the mutants' pixels",
    "plugins/planning/qdframe_planning/search/exhaustive.py": "exhaustive search, the tests' and benchmarks' oracle for small problems; no command runs it",
    "plugins/planning/qdframe_planning/search/planners.py": "typing Protocols of the planner interface only: mutmut finds nothing to mutate",
}
LEFT_OUT.update(dict.fromkeys((
    "qdframe/__init__.py", "qdframe/containers/__init__.py", "qdframe/emitters/__init__.py",
    "qdframe/executors/__init__.py", "qdframe/tasks/__init__.py", "plugins/hexapod/qdframe_hexapod/__init__.py",
    "plugins/planning/qdframe_planning/__init__.py", "plugins/quadruped/qdframe_quadruped/__init__.py",
    "qdframe/operators/__init__.py", "qdframe/schedulers/__init__.py", "qdframe/storage/__init__.py",
    "qdframe/recipes/__init__.py", "qdframe/runs/__init__.py", "qdframe/analysis/__init__.py", "qdframe/cli/__init__.py",
    "plugins/hexapod/qdframe_hexapod/study/__init__.py", "plugins/planning/qdframe_planning/maps/__init__.py",
    "plugins/planning/qdframe_planning/search/__init__.py", "plugins/planning/qdframe_planning/adapt/__init__.py"),
    "a package's __init__: imports and names only"))
LEFT_OUT.update({
    "qdframe/cli/__main__.py": "python -m qdframe.cli: one call of main",
    "qdframe/runs/progress.py": "printing: a tqdm bar or progress lines on stderr (tests/test_pipeline_oracles2.py and test_cli.py read them)",
    "qdframe/legacy.py": "the old import paths of moved modules and renamed names: a table, an import hook and a __getattr__ maker; tests/test_house.py tries every one",
    "plugins/planning/qdframe_planning/errors.py": "an exception class only",
})
# what a module's tests may read: the core, every test folder (helpers beside the tests), the
# recipes and the docs (the rover tutorial's plugin)
# tests left out of every module's run (--deselect): ones another change in progress breaks
DESELECT: list[str] = []
COPY = ["qdframe", "tests", "recipes", "docs", f"{HEXAPOD}/tests", f"{PLANNING}/tests", "plugins/quadruped/tests",
        "plugins/quadruped/recipes", f"{PLANNING}/arenas"]


def scratch_copy(name: str, work: Path) -> tuple[Path, str]:
    """A copy of what the module's tests need, the module's package at the top (mutmut imports
    mutated code from the project's root, so a plugin's package moves up from plugins/X/)."""
    source, root, tests = MODULES[name]
    tests = [t for t in tests if (REPO / t.split("::")[0]).exists()]  # a test file not written yet
    dest = work / name
    if dest.exists():
        shutil.rmtree(dest)
    dest.mkdir(parents=True)
    for rel in COPY:
        src = REPO / rel
        (dest / rel).parent.mkdir(parents=True, exist_ok=True)
        if src.is_dir():
            shutil.copytree(src, dest / rel, ignore=shutil.ignore_patterns("__pycache__"))
        elif src.exists():
            shutil.copy2(src, dest / rel)
    package = Path(source).relative_to(root).parts[0]
    if root != ".":
        shutil.copytree(REPO / root / package, dest / package, ignore=shutil.ignore_patterns("__pycache__"))
    mutated = str(Path(source).relative_to(root))
    lines = ["[mutmut]", f"source_paths={package}/", f"only_mutate={mutated}",
             "also_copy=", *[f"    {d}" for d in COPY if d not in ("qdframe", "tests")],
             "pytest_add_cli_args_test_selection=", *[f"    {t}" for t in tests],
             "pytest_add_cli_args=", "    -p", "    no:cacheprovider", "    -q",
             *[f"    --deselect\n    {t}" for t in DESELECT],
             "timeout_multiplier=5.0", ""]  # 15 by default: minutes for a mutant that loops forever
    (dest / "setup.cfg").write_text("\n".join(lines))
    return dest, mutated


def function_lines(path: Path) -> dict[str, int]:
    """'Class.method' / 'function' -> line of its ``def``."""
    out: dict[str, int] = {}

    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                out[prefix + child.name] = child.lineno
            elif isinstance(child, ast.ClassDef):
                visit(child, prefix + child.name + ".")
    visit(ast.parse(path.read_text()), "")
    return out


def describe(mutmut: list[str], cwd: Path, mutant: str, mutated: str, defs: dict[str, int]) -> dict:
    """File, line, function and the removed / added lines of one mutant (from ``mutmut show``)."""
    local = mutant.split(".")[-1]
    m = re.match(r"x[ǁ_](.*?)__mutmut_\d+$", local)
    function = m.group(1).replace("ǁ", ".").strip(".") if m else local
    diff = subprocess.run(mutmut + ["show", mutant], cwd=cwd, capture_output=True, text=True).stdout
    removed, added, line, offset = [], [], None, None
    for text in diff.splitlines():
        if text.startswith("@@"):
            offset = int(re.match(r"@@ -(\d+)", text).group(1)) - 1
        elif offset is None or text.startswith(("---", "+++")):
            continue
        elif text.startswith("-"):
            removed.append(text[1:].strip())
            line = line or defs.get(function, 1) + offset
            offset += 1
        elif text.startswith("+"):
            added.append(text[1:].strip())
        else:
            offset += 1
    return {"file": mutated, "line": line, "function": function,
            "change": " / ".join(removed) + "  ->  " + " / ".join(added)}


def key(d: dict) -> str:
    return f"{d['file']} | {d['function']} | {d['change']}"


def run_module(name: str, work: Path, children: int, mutmut: list[str], report_only: bool) -> dict:
    source, root, _ = MODULES[name]
    if report_only:
        dest = work / name
    else:
        dest, _ = scratch_copy(name, work)
        # one OpenMP / BLAS thread: mutmut forks a warm process per mutant, and GNU OpenMP's thread
        # pool (scikit-learn's k-means) deadlocks in a forked child, so every CVT mutant "timed out"
        threads = {v: "1" for v in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS")}
        env = dict(os.environ, PYTHONDONTWRITEBYTECODE="1", **threads)
        with open(dest / "mutmut.log", "w") as f:
            subprocess.run(["nice", "-n", "5"] + mutmut + ["run", "--max-children", str(children)],
                           cwd=dest, stdout=f, stderr=subprocess.STDOUT, env=env)
    out = subprocess.run(mutmut + ["results", "--all", "true"], cwd=dest, capture_output=True, text=True).stdout
    status = dict(re.findall(r"^\s*(\S+): (.+)$", out, re.M))
    defs = function_lines(REPO / source)
    return {"status": status, "describe": lambda m: describe(mutmut, dest, m, source, defs)}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("modules", nargs="*", help=f"among: {', '.join(MODULES)} (all by default)")
    p.add_argument("--work", type=Path, help="scratch folder (kept; a temporary one by default)")
    p.add_argument("--children", type=int, default=1, help="parallel mutants (default 1: shared cores)")
    p.add_argument("--list", action="store_true")
    p.add_argument("--report", action="store_true", help="only read the results already in --work")
    p.add_argument("--extra-tests", nargs="+", default=[], metavar="TEST",
                   help="more test files (or FILE::TEST) for the modules given, this run only")
    p.add_argument("--deselect", nargs="+", default=[], metavar="FILE::TEST",
                   help="tests left out of this run (ones a change in progress breaks); say so with the scores")
    p.add_argument("--record", action="store_true", help=f"write the scores measured into {SCORES.name}")
    p.add_argument("--check", action="store_true", help=f"exit 1 on a score below {FLOOR * 100:.0f}%% or below "
                   f"{SCORES.name}'s, or on a module neither measured nor left out")
    args = p.parse_args(argv)
    if args.list:
        for name, (source, _, tests) in MODULES.items():
            print(f"{name:11} {source:45} {' '.join(tests)}")
        return 0
    unknown = [m for m in args.modules if m not in MODULES]
    if unknown:
        p.error(f"unknown module(s) {unknown}; choose among {', '.join(MODULES)}")
    DESELECT.extend(args.deselect)
    for name in args.modules if args.extra_tests else ():
        source, root, tests = MODULES[name]
        MODULES[name] = (source, root, tests + [t for t in args.extra_tests if t not in tests])
    if importlib.util.find_spec("mutmut") is None:
        p.error(f"mutmut is not installed beside {sys.executable}: pip install -e \".[mutation]\"")
    # started with -c, not its script: a test's spawned worker re-imports the main script, and
    # mutmut's, imported from the test's own folder, cannot find its config and takes the run down
    mutmut = [sys.executable, "-c", "from mutmut.__main__ import cli; cli()"]
    equivalent = {}
    for path in sorted(EQUIVALENT.glob("*.yaml")):
        equivalent.update(yaml.safe_load(path.read_text()) or {})
    unlisted = unlisted_modules()
    if args.check and unlisted:
        print("Modules neither measured (MODULES) nor left out with a reason (LEFT_OUT):\n  "
              + "\n  ".join(unlisted))
        return 1
    work = args.work or Path(tempfile.mkdtemp(prefix="qdframe-mutation-"))
    rows, survivors, excluded, broken, partial = [], [], [], [], []
    for name in args.modules or list(MODULES):
        if args.report and not (work / name / "mutants").exists():
            continue
        result = run_module(name, work, args.children, mutmut, args.report)
        status = result["status"]
        if status and all(s == "not checked" for s in status.values()):
            # mutmut's clean run of the tests failed (a test fails without any mutant): no
            # mutant was run, and a score of 0 would be recorded as if measured
            print(f"{name}: no mutant run, the tests fail on the unmutated code (see {work / name}/mutmut.log); "
                  f"not scored", flush=True)
            broken.append(name)
            continue
        # a run stopped part-way (--report on it): the mutants not run yet are left out of the
        # score and counted apart; such a module is never recorded
        not_run = sum(s == "not checked" for s in status.values())
        status = {m: s for m, s in status.items() if s != "not checked"}
        if not_run:
            partial.append(name)
        # a mutant that makes a test raise KeyboardInterrupt (qdframe/runs/interrupts.py's) is reported
        # "interrupted by user": its tests did not pass, so it is killed
        killed_statuses = ("killed", "check was interrupted by user")
        killed = sum(s in killed_statuses for s in status.values())
        bad = {m: s for m, s in status.items() if s not in killed_statuses}
        equiv, live = 0, []
        for mutant, s in sorted(bad.items()):
            d = result["describe"](mutant)
            d["status"] = s
            if key(d) in equivalent and s == "survived":
                equiv += 1
                excluded.append((d, equivalent[key(d)]))
            else:
                live.append(d)
        # timeouts count as killed (the mutant hangs the tests), as mutmut and cosmic-ray both do;
        # shown apart, since on a busy machine a slow mutant can time out without hanging
        timeouts = sum(d["status"] == "timeout" for d in live)
        killed += timeouts
        live = [d for d in live if d["status"] != "timeout"]
        total = len(status) - equiv
        rows.append((name, killed, total, equiv, timeouts, killed / total if total else float("nan")))
        survivors += live
        print(f"{name}: {killed} / {total} killed, {equiv} equivalent excluded"
              + (f" (partial: {not_run} more mutants not run)" if not_run else ""), flush=True)
    print(f"\n| module | killed / total | score | of which timeouts | equivalent (excluded) |\n|---|---:|---:|---:|---:|")
    for name, killed, total, equiv, timeouts, score in rows:
        print(f"| {name} | {killed} / {total} | {100 * score:.1f} % | {timeouts} | {equiv} |")
    print(f"\nSurviving mutants ({len(survivors)}):")
    for d in sorted(survivors, key=lambda d: (d["file"], d["line"] or 0)):
        print(f"  {d['file']}:{d['line']} [{d['status']}] {d['function']}: {d['change']}")
    print(f"\nEquivalent mutants, excluded ({len(excluded)}; reasons from {EQUIVALENT.name}/):")
    for d, reason in excluded:
        print(f"  {d['file']}:{d['line']} {d['function']}: {d['change']}\n      {reason}")
    print(f"\nScratch copies in {work}")
    recorded = json.loads(SCORES.read_text()) if SCORES.exists() else {}
    if args.record:
        for name, killed, total, equiv, timeouts, score in rows:
            if name in partial:
                print(f"{name}: not recorded, its run is partial")
                continue
            recorded[name] = {"killed": killed, "total": total, "equivalent": equiv, "score": round(score, 4)}
        SCORES.write_text(json.dumps(dict(sorted(recorded.items())), indent=1) + "\n")
        print(f"Recorded {len(rows)} module(s) in {SCORES}")
    if broken:
        print(f"Not scored (their tests fail unmutated): {', '.join(broken)}")
    if args.check:
        falls = check_scores(rows, recorded) + [f"{name}: not scored, its tests fail unmutated" for name in broken]
        print("\n" + ("\n".join(falls) if falls else f"check: {len(rows)} module(s) at or above {FLOOR:.0%} "
                                                      f"and their recorded scores"))
        return 1 if falls else 0
    return 1 if broken else 0


def check_scores(rows: list[tuple], recorded: dict) -> list[str]:
    """One line per module measured below FLOOR, below its recorded score by more than one
    mutant, or with no recorded score."""
    out = []
    for name, killed, total, _equiv, _timeouts, score in rows:
        before = recorded.get(name)
        if score < FLOOR:
            out.append(f"{name}: {100 * score:.1f} %, below {FLOOR:.0%}")
        elif before is None:
            out.append(f"{name}: no recorded score (run it with --record once its tests are in)")
        elif killed < round(before["score"] * total) - 1:
            out.append(f"{name}: {100 * score:.1f} %, below its recorded {100 * before['score']:.1f} %")
    return out


def unlisted_modules() -> list[str]:
    """The core's and the plugins' modules that are neither in MODULES nor in LEFT_OUT."""
    listed = {source for source, _, _ in MODULES.values()} | set(LEFT_OUT)
    found = [p.relative_to(REPO).as_posix() for p in sorted(REPO.glob("qdframe/**/*.py"))
             + sorted(REPO.glob("plugins/*/qdframe_*/**/*.py"))]
    return [f for f in found if f not in listed]


if __name__ == "__main__":
    sys.exit(main())
