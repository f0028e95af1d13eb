# Simulation stage (issue 3): library seqsync_sim (MuJoCo) and its subcommands.
