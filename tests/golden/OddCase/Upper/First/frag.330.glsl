#version 330

uniform sampler2D DiffuseSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = texture(DiffuseSampler, v_TEXCOORD0);
}

