"""Reading and writing floored documents and the layers other programs read."""
