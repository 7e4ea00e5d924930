raise RuntimeError("discovery imported a plugin package")
