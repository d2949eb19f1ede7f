#version 330

uniform sampler2D imageSampler;

in vec2 v_TEXCOORD0;
layout(location = 0) out vec4 o_COLOR0;

void main()
{
    o_COLOR0 = texture(imageSampler, v_TEXCOORD0);
}

