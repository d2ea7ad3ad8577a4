"""One exception hierarchy for collsim.

Every error a user can cause derives from :class:`CollsimError`; the CLI maps it to a one-line
message and exit code 2 (``--debug`` shows the traceback).  Kernels never raise: a case that fails
numerically gets a status code in its result row instead (see ``collsim.kernels.layout``).
"""


class CollsimError(Exception):
    """Base class of every error collsim raises on purpose."""

    exit_code = 2


class ScenarioError(CollsimError, ValueError):
    """A scenario (or sweep) file is malformed or non-physical.

    The message names the TOML key path, the rule, the given value and what would be valid.
    """

    def __init__(self, key: str, rule: str, value=None, allowed: str | None = None):
        self.key, self.rule, self.value, self.allowed = key, rule, value, allowed
        msg = f"{_short(key)}: {rule}"
        if value is not None:
            msg += f" (got {_short(repr(value))})"
        if allowed:
            msg += f"; allowed: {allowed}"
        super().__init__(msg)


#: longest key or value an error message repeats (a 50 MB value must not become a 50 MB message)
SHOWN = 120


def _short(text: str) -> str:
    text = str(text)
    return text if len(text) <= SHOWN else f"{text[:SHOWN - 30]}… ({len(text)} characters)"


def grouped_failures(failures: dict, n_cases: int, max_examples: int = 3) -> ScenarioError:
    """One error for the failing cases of a sweep, grouped by rule: ``failures`` maps (key, rule,
    allowed) to [(case index, {swept key: value})]."""
    n_bad = sum(len(v) for v in failures.values())
    parts = []
    for (key, rule, allowed), cases in failures.items():
        ex = "; ".join(f"case {i}: " + ", ".join(f"{k} = {v:g}" for k, v in over.items())
                       for i, over in cases[:max_examples])
        parts.append(f"{len(cases)} × {key}: {rule}" + (f" (allowed: {allowed})" if allowed else "") + f" — e.g. {ex}")
    return ScenarioError("sweep.parameters", f"{n_bad} of {n_cases} cases fail validation: " + " | ".join(parts))


class ScenarioFileError(CollsimError, OSError):
    """A scenario file cannot be read or is not valid TOML."""


class OutputError(CollsimError, OSError):
    """Results cannot be written where asked."""
