"""Built-in plugins, registered through the same entry points (group ``omnidex``) as third-party ones."""
