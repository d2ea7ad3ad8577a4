"""Arrow tables (one schema module) and atomic Parquet files."""
from .parquet import read_metadata, write_table_atomic
from .schema import (ENERGY_COLUMNS, PENETRATION_COLUMNS, TIMESERIES_COLUMNS, energy_schema, energy_table,
                     penetration_schema, penetration_table, timeseries_schema, timeseries_table)

__all__ = ["ENERGY_COLUMNS", "PENETRATION_COLUMNS", "TIMESERIES_COLUMNS", "energy_schema", "energy_table",
           "penetration_schema", "penetration_table", "read_metadata", "timeseries_schema", "timeseries_table",
           "write_table_atomic"]
