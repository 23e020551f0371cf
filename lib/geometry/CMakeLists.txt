# ecodrive_geometry: sources are listed explicitly below (added as the room grows).
