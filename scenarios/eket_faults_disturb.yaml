# What the person does during the EKET run of figure 5.4 (CONTRACTS.md, "Fault recovery with a
# person"): the green leg is left alone.
- {object: pink_bar, step: 5, do: take}     # taken before placing: dropped, the person places it
- {object: yellow_bar, step: 4, do: take}   # taken after the pick: dropped, the robot retries
- {object: yellow_bar, do: needs_help}      # then it needs the person to align it
- {object: blue_leg, step: 2, do: take}     # taken before the pick: missed, the robot retries
- {object: blue_leg, do: needs_help}        # then it needs positioning too
- {object: purple_top, do: out_of_reach}    # beyond the robot's reach: the person hands it over
