# ecodrive_experiment: sources are listed explicitly below (added as the room grows).
