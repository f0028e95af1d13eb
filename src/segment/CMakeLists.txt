# Segmenter stage (issue 4): library seqsync_segment and its subcommands.
