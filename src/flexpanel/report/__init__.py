"""The reproduction report: the paper's claims against the regenerated results, and the paper's errata.

- :mod:`.results`: the result tables by name (which notebook writes each, which
  function builds it), saved and read back;
- :mod:`.claims`: the claims table (paper value, reproduced value, status, reason);
- :mod:`.errata`: every inconsistency found in the paper, with computed evidence;
- :mod:`.recorded`: the benchmark medians recorded by ``make bench-record``.

May import: every other subpackage (it reads the labels their result tables use).
"""

from .claims import STATUSES, claims_table, reading
from .errata import errata_table
from .results import Results, read_result, save_result

__all__ = ["claims_table", "reading", "errata_table", "STATUSES", "Results", "read_result", "save_result"]
