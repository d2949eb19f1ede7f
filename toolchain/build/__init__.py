"""generated/: what build writes, the manifest, and the staleness check."""
