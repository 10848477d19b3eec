base: {}
Prefix: "y_"
Include: <parts/arm_conv.yml>
Edit y_link0 (base): {}
