# What every library shares: checks and error tiers, file:line:column locations (one formatter),
# text fields, the warn-once-and-count channel.
superz_add_library(base)
