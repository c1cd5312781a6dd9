"""Data files of the taxonomy knowledge base (a package so that wheels ship ``feix.yaml``)."""
