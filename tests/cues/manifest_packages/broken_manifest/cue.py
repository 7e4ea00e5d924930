raise RuntimeError("discovery imported a plugin module")
