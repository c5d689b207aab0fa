"""The reproduction report: the paper's claims against the regenerated results, and the paper's errata.

- :mod:`.results`: the result tables by name (which notebook writes each, which
  builder builds it), saved and read back;
- :mod:`.compute`: every result table afresh from its builder, without the notebooks (for the tests);
- :mod:`.claims`: the claims table (paper value, reproduced value, status, reason);
- :mod:`.errata`: every error found in the paper, its wording in ``data/errata.csv`` filled by
  :mod:`.templates` with the values that :mod:`.errata_section4` and :mod:`.errata_section2` read
  from the results (through :mod:`.evidence`).

The recorded timings that the claims judge are data (:mod:`flexpanel.data.recorded`).

May import: every other subpackage (it reads the labels their result tables use).
"""

from .claims import STATUSES, claims_table, reading
from .errata import errata_reading, errata_table
from .results import Results, read_result, save_result

__all__ = ["claims_table", "reading", "errata_table", "errata_reading", "STATUSES", "Results", "read_result", "save_result"]
