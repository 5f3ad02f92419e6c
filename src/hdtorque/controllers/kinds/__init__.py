"""One module per controller kind; each defines ``KIND`` (see :mod:`.base`)."""
