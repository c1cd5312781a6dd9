"""Built-in sims plugins."""
