"""Errors a user can cause and fix. The command line prints them as one line and exits with 2."""


class UserError(Exception):
    """A problem in the user's input (recipe, file, run folder), with a message that says where."""


class RecipeError(UserError):
    """A recipe that cannot run: unknown key, wrong type, missing field, unknown component."""


class CheckpointError(UserError):
    """A checkpoint or run folder that is corrupt, incomplete or does not match the recipe."""


class Interrupted(KeyboardInterrupt):
    """A Ctrl-C, with what the user can do next (``hint``: one clause, for the one-line message)."""

    def __init__(self, hint: str) -> None:
        super().__init__(hint)
        self.hint = hint
