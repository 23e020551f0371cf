# ecodrive_safety: sources are listed explicitly below (added as the room grows).
