"""Population synthesis over a Dask cluster (``dask.distributed``).

``run_population(client, planets, ...)`` splits a DataFrame of planets into chunks, evolves
each chunk on a worker (``kelvin.population`` on one thread per task; a worker with several
threads runs several chunks at once) and merges the chunks' tables as ``kelvin grid merge``
does. The result is the table ``kelvin.population`` (and so ``kelvin.grid``'s layout)
returns on one machine, row for row.
"""

from __future__ import annotations

from typing import Any, Dict, List, Optional, Sequence

import pandas as pd

from . import DEFAULT_COLUMNS, _grid_frame, _kelvin, _planet_records, _plain

__all__ = ["run_population"]


def _run_chunk(
    base: Dict[str, Any],
    planets: List[Dict[str, Any]],
    ages_gyr: Optional[List[float]],
    columns: List[str],
    timing: bool,
    offset: int,
) -> str:
    return _kelvin.population_csv(base, planets, ages_gyr, columns, 1, timing, offset)


def run_population(
    client: Any,
    planets: pd.DataFrame,
    ages_gyr: Optional[Sequence[float]] = None,
    columns: Sequence[str] = DEFAULT_COLUMNS,
    tasks: Optional[int] = None,
    timing: bool = True,
    **config: Any,
) -> pd.DataFrame:
    """Evolves every planet (row) of ``planets`` on the workers of ``client`` (a
    ``dask.distributed.Client``) and returns ``kelvin.population(planets, ages_gyr,
    columns, **config)``'s table (``ages_gyr`` by default the end of each run): one row per planet and age (run_id = the planet's
    position), failed planets as rows with their reason. ``tasks`` chunks (default: four per
    worker thread, at most one per planet); ``timing=False`` leaves ``wall_s`` empty.
    Every planet's configuration is checked here before anything is sent to the cluster."""
    base = _plain(config)
    records = _planet_records(planets)
    ages = None if ages_gyr is None else [float(a) for a in ages_gyr]
    cols = list(columns)
    # refuse bad input here: every planet is validated, none is run
    _kelvin.population_csv(base, records, ages, cols, 1, False, 0, True)
    if tasks is None:
        threads = sum(client.nthreads().values()) or 1
        tasks = 4 * threads
    n = len(records)
    tasks = max(1, min(int(tasks), n))
    bounds = [round(k * n / tasks) for k in range(tasks + 1)]
    futures = [
        client.submit(_run_chunk, base, records[a:b], ages, cols, timing, a, pure=False)
        for a, b in zip(bounds[:-1], bounds[1:])
        if b > a
    ]
    texts = client.gather(futures)
    return _grid_frame(_kelvin.merge_csv(list(texts)))
