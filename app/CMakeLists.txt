# app: the ffconform CLI
