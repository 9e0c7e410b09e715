"""Run records shared by both backends: the backend protocol, extremes of a run, run inputs."""
