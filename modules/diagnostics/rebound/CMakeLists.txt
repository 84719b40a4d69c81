slsdem_add_module(diagnostics.rebound SOURCES rebound.c)
