"""Writing results: streamed, atomic Parquet files and provenance."""
from auglab.outputs.parquet import ParquetStream, arrow_safe, atomic_path, read_table, write_table
from auglab.outputs.provenance import provenance

__all__ = ["ParquetStream", "arrow_safe", "atomic_path", "write_table", "read_table", "provenance"]
