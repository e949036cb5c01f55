from typing import Any, Optional, Sequence

import pandas as pd

def run_population(
    client: Any,
    planets: pd.DataFrame,
    ages_gyr: Optional[Sequence[float]] = None,
    columns: Sequence[str] = ...,
    tasks: Optional[int] = None,
    timing: bool = True,
    **config: Any,
) -> pd.DataFrame:
    """kelvin.population over the workers of a dask.distributed Client: the same table."""
