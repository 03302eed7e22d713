# The whole arm (issue 15, paper section 4.1): seven joints, 2187 states, the curious agent
# with the incremental solver its spec gives, over three seeds (docs/results.md, "The whole
# arm"). Run it:
#   build/curious study studies/whole-arm.yaml --out runs/whole-arm --jobs 2
name: whole-arm
experiment: whole-arm
seeds: 1-3
