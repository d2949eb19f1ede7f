#version 330

uniform sampler2D baseSampler;

in vec4 v_COLOR0;
in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = texture(baseSampler, v_TEXCOORD0) * v_COLOR0;
}

