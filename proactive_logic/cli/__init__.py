"""The ``proactive`` command: :mod:`.arguments` (the parser), :mod:`.options`
(shared options, examples, exit codes), :mod:`.commands` and :mod:`.check`
(one thin function per command), :mod:`.common` (what commands share) and
:mod:`.main` (errors to one line and an exit code)."""

from .main import main
from .options import EXAMPLES

__all__ = ["main", "EXAMPLES"]
