"""CLI sub-commands. Add a module name here when you add a command."""

COMMAND_MODULES: list[str] = ["plan", "env", "reference", "bench", "simulate", "table", "demo", "se2", "optimum",
                               "campaign"]
