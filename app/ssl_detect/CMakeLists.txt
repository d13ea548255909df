# ssl-detect: added with the detector
