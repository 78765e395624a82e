# The main experiment on one host: ./nr5g run starts it once per scenario and
# profile. Processes are listed upstream first: that is the order the
# launcher stops them in, so each one's writers flush to the next.
name: experiment
description: the paper's experiment, every process on this host over DDS (loopback)
vars:
  scenario: paper_fr1
  profile: default
  rate: "40"
  out: results/manual
  domain: "0"
env:
  NR5G_DDS_PROFILES: ${source}/config/dds/local.xml
  NR5G_DOMAIN: ${domain}
processes:
  - name: robot_sim
    command: [robot_sim, --scenario, "${scenario}", --profile, "${profile}", --rate, "${rate}",
              --wait, "nr5g/ground_truth:1"]
    ends_stack: true
  - name: evaluator
    command: [evaluator, --scenario, "${scenario}", --profile, "${profile}", --out, "${out}"]
