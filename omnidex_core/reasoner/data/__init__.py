"""Data of the reasoner: the labelled benchmark set (a package so that wheels ship ``bench_labels.jsonl``)."""
