#version 330

uniform sampler2D baseSampler;

in vec4 v_COLOR0;
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    vec4 _102 = texture(baseSampler, v_TEXCOORD0);
    o_COLOR0 = mix(v_COLOR0, _102, vec4(_102.w));
}

