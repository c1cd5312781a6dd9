"""Built-in llms plugins."""
