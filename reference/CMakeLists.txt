# reference: Mesa through OSMesa
