#version 120

uniform sampler2D imageSampler;

varying vec2 v_TEXCOORD0;

void main()
{
    gl_FragData[0] = texture2D(imageSampler, v_TEXCOORD0);
}

