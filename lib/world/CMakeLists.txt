# ecodrive_world: sources are listed explicitly below (added as the room grows).
