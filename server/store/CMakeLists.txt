# kerf_store (helper writes this)
