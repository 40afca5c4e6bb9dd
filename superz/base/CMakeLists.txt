# What every library shares: checks and error tiers, file:line:column locations, text fields.
superz_add_library(base)
