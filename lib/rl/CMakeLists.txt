# ecodrive_rl: sources are listed explicitly below (added as the room grows).
