"""Planning domains as data: the thesis's shoring domain and the logistics domain."""
