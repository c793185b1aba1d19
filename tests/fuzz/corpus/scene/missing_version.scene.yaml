boxes: {}
