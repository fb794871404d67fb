"""Built-in benchmark tasks."""
