# Tests of the Segmenter stage.
